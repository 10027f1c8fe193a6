// What the sensor models share: the per-row noise streams, the camera's own noiseless render and
// the check of a caller's G-buffer that CaptureFrom reads instead of rendering.
#pragma once

#include <cstdint>
#include <string_view>

#include "core/camera.h"
#include "core/rng.h"
#include "render/renderer.h"

namespace posebench::render::internal {

// Noise streams: one per (frame, purpose, row), so rows can be processed in parallel. Purposes:
// 1 kinect_v1, 2 tof.
core::Rng RowRng(uint64_t seed, uint64_t frame, uint64_t purpose, int row);

// The camera's noiseless render: depth, and camera-frame normals when `normals`.
GBuffer RenderIdeal(Renderer& renderer, const core::Camera& camera, bool normals);

// Throws an internal Error unless `ideal` holds a depth image (and normals when `normals`) of the
// camera's size; `sensor` names the sensor in the message.
void CheckIdeal(const GBuffer& ideal, const core::Camera& camera, bool normals,
                std::string_view sensor);

}  // namespace posebench::render::internal
