#include "scene/json_reader.hpp"

#include <climits>
#include <cmath>

namespace buoy {
namespace {

std::string shown(const nlohmann::json& v) {
    std::string s = v.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}

}  // namespace

void check_json_nesting(const std::string& text, const std::string& file, size_t max_depth) {
    size_t depth = 0, line = 1, column = 0;
    bool in_string = false, escaped = false;
    for (const char c : text) {
        ++column;
        if (c == '\n') line += 1, column = 0;
        if (in_string) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                in_string = false;
            continue;
        }
        if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > max_depth)
                throw SceneError(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                                 ": arrays and objects nested deeper than " +
                                 std::to_string(max_depth) + " levels");
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

std::string JsonReader::key_path(std::string_view key) const {
    if (path_.empty()) return std::string(key);
    if (!key.empty() && key.front() == '[') return path_ + std::string(key);
    return path_ + "." + std::string(key);
}

void JsonReader::fail(std::string_view key, std::string_view message) const {
    std::string where = key_path(key);
    std::string msg = file_ + ": " + (where.empty() ? std::string("(top level)") : where) + ": " +
                      std::string(message);
    if (value_.is_object() && value_.contains(key)) msg += " (got " + shown(value_.at(key)) + ")";
    throw SceneError(msg);
}

void JsonReader::fail_here(std::string_view message) const {
    throw SceneError(file_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " +
                     std::string(message) + " (got " + shown(value_) + ")");
}

JsonReader JsonReader::child(std::string_view key) const {
    if (!value_.contains(key)) fail(key, "is required");
    return JsonReader(value_.at(key), file_, key_path(key));
}

size_t JsonReader::array_size() const {
    if (!value_.is_array()) fail_here("must be an array");
    return value_.size();
}

JsonReader JsonReader::element(size_t index) const {
    return JsonReader(value_.at(index), file_,
                      key_path(std::string(1, '[').append(std::to_string(index)).append("]")));
}

void JsonReader::expect_object(std::initializer_list<std::string_view> allowed) const {
    if (!value_.is_object()) fail_here("must be an object");
    for (const auto& [key, v] : value_.items()) {
        bool known = false;
        for (auto a : allowed) known = known || a == key;
        if (!known) {
            std::string list;
            for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
            fail(key, "unknown key (allowed here: " + list + ")");
        }
    }
}

bool JsonReader::is_finite_float(const nlohmann::json& v) {
    return v.is_number() && std::isfinite(v.get<double>()) && std::isfinite(v.get<float>());
}

double JsonReader::as_number(const nlohmann::json& v, std::string_view key) const {
    if (!v.is_number()) fail(key, "must be a number");
    if (!is_finite_float(v)) fail(key, "must be finite (at most 3.4e38 in size)");
    return v.get<double>();
}

double JsonReader::number(std::string_view key, double fallback) const {
    if (!value_.contains(key)) return fallback;
    return as_number(value_.at(key), key);
}

double JsonReader::required_number(std::string_view key) const {
    if (!value_.contains(key)) fail(key, "is required");
    return as_number(value_.at(key), key);
}

long JsonReader::integer(std::string_view key, long fallback) const {
    if (!value_.contains(key)) return fallback;
    const auto& v = value_.at(key);
    if (!v.is_number_integer()) fail(key, "must be an integer");
    if (v.is_number_unsigned() && v.get<unsigned long>() > (unsigned long)LONG_MAX)
        fail(key, "is too large");
    return v.get<long>();
}

bool JsonReader::boolean(std::string_view key, bool fallback) const {
    if (!value_.contains(key)) return fallback;
    const auto& v = value_.at(key);
    if (!v.is_boolean()) fail(key, "must be true or false");
    return v.get<bool>();
}

std::string JsonReader::string(std::string_view key, std::string_view fallback) const {
    if (!value_.contains(key)) return std::string(fallback);
    const auto& v = value_.at(key);
    if (!v.is_string()) fail(key, "must be a string");
    return v.get<std::string>();
}

std::string JsonReader::required_string(std::string_view key) const {
    if (!value_.contains(key)) fail(key, "is required");
    return string(key, "");
}

glm::vec3 JsonReader::as_vec3(const nlohmann::json& v, std::string_view key) const {
    if (!v.is_array() || v.size() != 3) fail(key, "must be an array of 3 numbers");
    glm::vec3 out;
    for (int i = 0; i < 3; ++i) {
        if (!is_finite_float(v[size_t(i)])) fail(key, "must be an array of 3 finite numbers");
        out[i] = v[size_t(i)].get<float>();
    }
    return out;
}

glm::vec3 JsonReader::vec3(std::string_view key, glm::vec3 fallback) const {
    if (!value_.contains(key)) return fallback;
    return as_vec3(value_.at(key), key);
}

glm::vec3 JsonReader::required_vec3(std::string_view key) const {
    if (!value_.contains(key)) fail(key, "is required");
    return as_vec3(value_.at(key), key);
}

}  // namespace buoy
