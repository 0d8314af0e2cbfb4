#pragma once
// A linked GLSL program with named uniforms.
#include <string>

#include <epoxy/gl.h>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace buoy {

class ShaderProgram {
  public:
    ShaderProgram() = default;
    // Compiles and links; throws RenderError with the driver's log and the program's name.
    ShaderProgram(const std::string& name, const char* vertex_source, const char* fragment_source);
    ~ShaderProgram();
    ShaderProgram(ShaderProgram&& other) noexcept;
    ShaderProgram& operator=(ShaderProgram&& other) noexcept;
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    void use() const { glUseProgram(program_); }
    // Setters for the program in use; a uniform the compiler removed is ignored.
    void set(const char* name, int value) const;
    void set(const char* name, float value) const;
    void set(const char* name, const glm::vec2& value) const;
    void set(const char* name, const glm::vec3& value) const;
    void set(const char* name, const glm::vec4& value) const;
    void set(const char* name, const glm::mat4& value) const;

  private:
    GLint location(const char* name) const { return glGetUniformLocation(program_, name); }
    GLuint program_ = 0;
};

}  // namespace buoy
