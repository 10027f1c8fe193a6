// Images: Image<T> owns row-major, interleaved pixels (width x height x channels); ImageView<T> is
// a cheap non-owning window onto one, possibly strided (a crop). Images are move-only: copying
// pixels is always explicit (Clone), so no copy happens by accident on a hot path.
#pragma once

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace posebench::core {

// A window onto pixels owned elsewhere. T may be const. Element (x, y, c) lives at
// data[y * row_stride + x * channels + c]; row_stride is in elements, not bytes.
template <typename T>
class ImageView {
 public:
  using value_type = std::remove_const_t<T>;
  static_assert(std::is_arithmetic_v<value_type>, "ImageView holds arithmetic pixel types");

  ImageView() = default;
  ImageView(T* data, int width, int height, int channels = 1, std::ptrdiff_t row_stride = 0)
      : data_(data),
        width_(width),
        height_(height),
        channels_(channels),
        row_stride_(row_stride != 0 ? row_stride : std::ptrdiff_t{width} * channels) {
    assert(width >= 0 && height >= 0 && channels > 0);
  }

  // A view of mutable pixels converts to a view of const pixels.
  operator ImageView<const value_type>() const {  // NOLINT(google-explicit-constructor)
    return ImageView<const value_type>(data_, width_, height_, channels_, row_stride_);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  std::ptrdiff_t row_stride() const { return row_stride_; }
  bool empty() const { return width_ == 0 || height_ == 0; }
  T* data() const { return data_; }
  // True when rows follow each other without gaps, so the pixels are one span.
  bool IsContiguous() const { return row_stride_ == std::ptrdiff_t{width_} * channels_; }

  T& operator()(int x, int y, int c = 0) const {
    assert(x >= 0 && x < width_ && y >= 0 && y < height_ && c >= 0 && c < channels_);
    return data_[y * row_stride_ + std::ptrdiff_t{x} * channels_ + c];
  }
  T* Row(int y) const {
    assert(y >= 0 && y < height_);
    return data_ + y * row_stride_;
  }
  bool Contains(int x, int y) const { return x >= 0 && x < width_ && y >= 0 && y < height_; }

  // The sub-rectangle [x, x + w) x [y, y + h); it must lie inside this view.
  ImageView Crop(int x, int y, int w, int h) const {
    assert(x >= 0 && y >= 0 && w >= 0 && h >= 0 && x + w <= width_ && y + h <= height_);
    return ImageView(data_ + y * row_stride_ + std::ptrdiff_t{x} * channels_, w, h, channels_,
                     row_stride_);
  }

  void Fill(value_type value) const requires(!std::is_const_v<T>) {
    for (int y = 0; y < height_; ++y)
      std::fill(Row(y), Row(y) + std::ptrdiff_t{width_} * channels_, value);
  }

 private:
  T* data_ = nullptr;
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
  std::ptrdiff_t row_stride_ = 0;
};

// An owning, contiguous, row-major image. Move-only; use Clone() for a deep copy.
template <typename T>
class Image {
 public:
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                "Image holds arithmetic pixel types other than bool");
  using value_type = T;

  Image() = default;
  Image(int width, int height, int channels = 1, T fill = T{})
      : width_(width),
        height_(height),
        channels_(channels),
        pixels_(static_cast<size_t>(width) * height * channels, fill) {
    assert(width >= 0 && height >= 0 && channels > 0);
  }
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;
  Image(Image&& other) noexcept { *this = std::move(other); }
  Image& operator=(Image&& other) noexcept {
    width_ = std::exchange(other.width_, 0);
    height_ = std::exchange(other.height_, 0);
    channels_ = std::exchange(other.channels_, 1);
    pixels_ = std::move(other.pixels_);
    other.pixels_.clear();
    return *this;
  }
  ~Image() = default;

  // A deep copy of the pixels of `view` (any stride) into a new contiguous image.
  static Image CopyOf(ImageView<const T> view) {
    Image image(view.width(), view.height(), view.channels());
    const size_t row_elements = static_cast<size_t>(view.width()) * view.channels();
    for (int y = 0; y < view.height(); ++y) {
      std::copy(view.Row(y), view.Row(y) + row_elements, image.pixels_.data() + y * row_elements);
    }
    return image;
  }
  Image Clone() const { return CopyOf(view()); }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return pixels_.empty(); }
  size_t size() const { return pixels_.size(); }  // Number of elements, width * height * channels.

  T* data() { return pixels_.data(); }
  const T* data() const { return pixels_.data(); }
  std::span<T> pixels() { return pixels_; }
  std::span<const T> pixels() const { return pixels_; }

  T& operator()(int x, int y, int c = 0) { return view()(x, y, c); }
  const T& operator()(int x, int y, int c = 0) const { return view()(x, y, c); }

  ImageView<T> view() { return ImageView<T>(pixels_.data(), width_, height_, channels_); }
  ImageView<const T> view() const {
    return ImageView<const T>(pixels_.data(), width_, height_, channels_);
  }
  operator ImageView<T>() { return view(); }              // NOLINT(google-explicit-constructor)
  operator ImageView<const T>() const { return view(); }  // NOLINT(google-explicit-constructor)

  void Fill(T value) { std::fill(pixels_.begin(), pixels_.end(), value); }

 private:
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
  std::vector<T> pixels_;
};

// True when both views have the same shape and equal elements (compared with ==,
// so for floating point NaN != NaN; use memcmp-style comparison on the bytes when that matters).
template <typename T>
bool SameContents(ImageView<const T> a, ImageView<const T> b) {
  if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels())
    return false;
  const size_t row_elements = static_cast<size_t>(a.width()) * a.channels();
  for (int y = 0; y < a.height(); ++y) {
    if (!std::equal(a.Row(y), a.Row(y) + row_elements, b.Row(y))) return false;
  }
  return true;
}

}  // namespace posebench::core
