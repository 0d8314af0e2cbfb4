#pragma once
// Reads typed values out of a JSON tree while tracking the key path, so every error says
// "FILE: solver.time_step.cfl: must be > 0 (got -1)". Unknown keys are errors too: a typo
// must not silently fall back to a default.
#include <initializer_list>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "buoy/scene.hpp"

namespace buoy {

// Refuses JSON text whose arrays and objects nest deeper than `max_depth`, with a SceneError
// naming `file`, the line and column where it goes deeper, and the limit: one pass over the
// text, no recursion (nlohmann's parser is iterative, but dumping or walking a value
// recurses once per level).
void check_json_nesting(const std::string& text, const std::string& file, size_t max_depth);

class JsonReader {
  public:
    JsonReader(const nlohmann::json& value, std::string file, std::string path = "")
        : value_(value), file_(std::move(file)), path_(std::move(path)) {}

    const nlohmann::json& value() const { return value_; }
    const std::string& path() const { return path_; }
    bool has(std::string_view key) const { return value_.contains(key); }

    // Child readers.
    JsonReader child(std::string_view key) const;
    JsonReader element(size_t index) const;
    size_t array_size() const;  // the value must be an array

    // The value must be an object with no keys outside `allowed`.
    void expect_object(std::initializer_list<std::string_view> allowed) const;

    double number(std::string_view key, double fallback) const;
    double required_number(std::string_view key) const;
    long integer(std::string_view key, long fallback) const;
    bool boolean(std::string_view key, bool fallback) const;
    std::string string(std::string_view key, std::string_view fallback) const;
    std::string required_string(std::string_view key) const;
    glm::vec3 vec3(std::string_view key, glm::vec3 fallback) const;
    glm::vec3 required_vec3(std::string_view key) const;

    // A number that a float holds as a finite value: the solver keeps most values as floats,
    // where 3.5e38 would be infinity.
    static bool is_finite_float(const nlohmann::json& v);

    [[noreturn]] void fail(std::string_view key, std::string_view message) const;
    [[noreturn]] void fail_here(std::string_view message) const;

  private:
    std::string key_path(std::string_view key) const;
    double as_number(const nlohmann::json& v, std::string_view key) const;
    glm::vec3 as_vec3(const nlohmann::json& v, std::string_view key) const;

    const nlohmann::json& value_;
    std::string file_;
    std::string path_;
};

}  // namespace buoy
