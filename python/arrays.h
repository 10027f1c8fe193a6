// numpy views of posebench buffers without copies, for the Python module (python/module.cpp).
// An image or vector stays owned by the C++ object that holds it (a frame); the array's base is
// that object's Python handle, so the buffer lives as long as any array onto it. Arrays are
// writable views: writing into one changes the frame's buffer that every later access returns.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/image.h"

namespace posebench::python {

namespace py = pybind11;

// (H, W) for one channel, (H, W, C) otherwise; None for an empty image (a buffer not loaded).
template <typename T>
py::object ImageArray(const core::Image<T>& image, py::handle owner) {
  if (image.empty()) return py::none();
  const auto h = static_cast<py::ssize_t>(image.height());
  const auto w = static_cast<py::ssize_t>(image.width());
  const auto c = static_cast<py::ssize_t>(image.channels());
  const auto item = static_cast<py::ssize_t>(sizeof(T));
  std::vector<py::ssize_t> shape = {h, w};
  std::vector<py::ssize_t> strides = {w * c * item, c * item};
  if (c != 1) {
    shape.push_back(c);
    strides.push_back(item);
  }
  return py::array_t<T>(shape, strides, image.data(), owner);
}

// A C-contiguous array over `count` elements at `data`, owned by `owner`.
template <typename T>
py::array_t<T> BufferArray(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  return py::array_t<T>(std::move(shape), data, owner);
}

// An array that takes over `values` (moved into a capsule): the elements are not copied.
template <typename T>
py::array_t<T> VectorArray(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(values));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), heap->data(), owner);
}

}  // namespace posebench::python
