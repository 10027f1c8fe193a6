// The GL rasteriser shared by the osmesa and egl backend libraries: one indexed draw of the whole
// scene into a framebuffer with a float camera-depth target, an R32UI gl_PrimitiveID + 1 target and
// a 32-bit float depth buffer, then glReadPixels of both targets. Compiled into each backend
// library, linked there against that backend's GL (see rasterizer.h).
#define GL_GLEXT_PROTOTYPES 1
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <GL/glcorearb.h>

#include "render/gl/context.h"
#include "render/gl/rasterizer.h"

namespace posebench::render::gl {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position_world;
uniform mat4 clip_from_world;
uniform vec4 camera_z;
out float depth_camera;
void main() {
  gl_Position = clip_from_world * vec4(position_world, 1.0);
  depth_camera = dot(camera_z, vec4(position_world, 1.0));
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in float depth_camera;
layout(location = 0) out float depth_out;
layout(location = 1) out uint id_out;
void main() {
  depth_out = depth_camera;
  id_out = uint(gl_PrimitiveID) + 1u;
}
)";

class GlRasterizer final : public Rasterizer {
 public:
  explicit GlRasterizer(std::unique_ptr<Context> context) : context_(std::move(context)) {}

  bool Initialize() {
    if (!context_->MakeCurrent()) return Fail("cannot make the GL context current");
    const auto* vendor = reinterpret_cast<const char*>(glGetString(GL_VENDOR));
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    if (vendor == nullptr || renderer == nullptr || version == nullptr)
      return Fail("glGetString failed: no usable GL context");
    description_ = std::string(renderer) + " (" + vendor + ", OpenGL " + version + "), " +
                   context_->Describe();
    const GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = Compile(GL_FRAGMENT_SHADER, kFragmentShader);
    if (vs == 0 || fs == 0) return false;
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glBindFragDataLocation(program_, 0, "depth_out");
    glBindFragDataLocation(program_, 1, "id_out");
    glLinkProgram(program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint linked = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &linked);
    if (!linked) return Fail("GL program does not link: " + ProgramLog(program_));
    clip_from_world_location_ = glGetUniformLocation(program_, "clip_from_world");
    camera_z_location_ = glGetUniformLocation(program_, "camera_z");
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &vertex_buffer_);
    glGenBuffers(1, &index_buffer_);
    glGenFramebuffers(1, &framebuffer_);
    glGenRenderbuffers(3, renderbuffers_);
    return CheckGl("initialisation");
  }

  ~GlRasterizer() override {
    if (context_->MakeCurrent()) {
      glDeleteRenderbuffers(3, renderbuffers_);
      glDeleteFramebuffers(1, &framebuffer_);
      glDeleteBuffers(1, &index_buffer_);
      glDeleteBuffers(1, &vertex_buffer_);
      glDeleteVertexArrays(1, &vao_);
      glDeleteProgram(program_);
    }
  }

  const char* Describe() const override { return description_.c_str(); }
  const char* LastError() const override { return error_.c_str(); }

  bool SetMesh(const float* xyz, uint32_t num_vertices, const uint32_t* indices,
               uint32_t num_triangles) override {
    if (!context_->MakeCurrent()) return Fail("cannot make the GL context current");
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(num_vertices) * 3 * sizeof(float), xyz,
                 GL_DYNAMIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(num_triangles) * 3 * sizeof(uint32_t), indices,
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
    num_vertices_ = num_vertices;
    num_indices_ = static_cast<GLsizei>(3 * num_triangles);
    return CheckGl("uploading the mesh");
  }

  bool UpdatePositions(const float* xyz, uint32_t begin, uint32_t end) override {
    if (end > num_vertices_ || begin > end) return Fail("vertex range out of bounds");
    if (!context_->MakeCurrent()) return Fail("cannot make the GL context current");
    glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(begin) * 3 * sizeof(float),
                    static_cast<GLsizeiptr>(end - begin) * 3 * sizeof(float), xyz);
    return CheckGl("updating positions");
  }

  bool Render(int width, int height, const float clip_from_world[16], const float camera_z[4],
              float* depth_out, uint32_t* id_out) override {
    if (!context_->MakeCurrent()) return Fail("cannot make the GL context current");
    if (width != width_ || height != height_) {
      if (!ResizeTargets(width, height)) return false;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width, height);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    const GLfloat zero_depth[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    const GLuint zero_id[4] = {0, 0, 0, 0};
    const GLfloat far_depth = 1.0f;
    glClearBufferfv(GL_COLOR, 0, zero_depth);
    glClearBufferuiv(GL_COLOR, 1, zero_id);  // glClear does not clear integer targets.
    glClearBufferfv(GL_DEPTH, 0, &far_depth);
    glUseProgram(program_);
    glUniformMatrix4fv(clip_from_world_location_, 1, GL_FALSE, clip_from_world);
    glUniform4fv(camera_z_location_, 1, camera_z);
    glBindVertexArray(vao_);
    glDrawElements(GL_TRIANGLES, num_indices_, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, width, height, GL_RED, GL_FLOAT, depth_out);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT, id_out);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return CheckGl("rendering");
  }

 private:
  bool ResizeTargets(int width, int height) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    const GLenum formats[3] = {GL_R32F, GL_R32UI, GL_DEPTH_COMPONENT32F};
    const GLenum attachments[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_DEPTH_ATTACHMENT};
    for (int i = 0; i < 3; ++i) {
      glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[i]);
      glRenderbufferStorage(GL_RENDERBUFFER, formats[i], width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachments[i], GL_RENDERBUFFER, renderbuffers_[i]);
    }
    const GLenum draw_buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, draw_buffers);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      char message[96];
      std::snprintf(message, sizeof(message), "framebuffer incomplete (status 0x%x)", status);
      return Fail(message);
    }
    width_ = width;
    height_ = height;
    return CheckGl("allocating render targets");
  }

  GLuint Compile(GLenum type, const char* source) {
    const GLuint shader = glCreateShader(type);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint compiled = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &compiled);
    if (!compiled) {
      char log[1024] = {};
      glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
      glDeleteShader(shader);
      Fail(std::string("GL shader does not compile: ") + log);
      return 0;
    }
    return shader;
  }

  static std::string ProgramLog(GLuint program) {
    char log[1024] = {};
    glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
    return log;
  }

  bool CheckGl(const char* what) {
    const GLenum error = glGetError();
    if (error == GL_NO_ERROR) return true;
    char message[128];
    std::snprintf(message, sizeof(message), "GL error 0x%x while %s", error, what);
    return Fail(message);
  }

  bool Fail(std::string message) {
    error_ = std::move(message);
    return false;
  }

  std::unique_ptr<Context> context_;
  std::string description_;
  std::string error_;
  GLuint program_ = 0;
  GLint clip_from_world_location_ = -1;
  GLint camera_z_location_ = -1;
  GLuint vao_ = 0;
  GLuint vertex_buffer_ = 0;
  GLuint index_buffer_ = 0;
  GLuint framebuffer_ = 0;
  GLuint renderbuffers_[3] = {0, 0, 0};
  uint32_t num_vertices_ = 0;
  GLsizei num_indices_ = 0;
  int width_ = 0;
  int height_ = 0;
};

void WriteError(char* error, size_t error_size, const std::string& message) {
  if (error == nullptr || error_size == 0) return;
  std::snprintf(error, error_size, "%s", message.c_str());
}

}  // namespace
}  // namespace posebench::render::gl

extern "C" __attribute__((visibility("default"))) posebench::render::gl::Rasterizer*
PosebenchCreateRasterizer(char* error, size_t error_size) {
  using posebench::render::gl::GlRasterizer;
  std::string message;
  std::unique_ptr<posebench::render::gl::Context> context =
      posebench::render::gl::CreateContext(&message);
  if (context == nullptr) {
    posebench::render::gl::WriteError(error, error_size, message);
    return nullptr;
  }
  auto rasterizer = std::make_unique<GlRasterizer>(std::move(context));
  if (!rasterizer->Initialize()) {
    posebench::render::gl::WriteError(error, error_size, rasterizer->LastError());
    return nullptr;
  }
  return rasterizer.release();
}
