#pragma once
// The checkpoint's byte format (io/checkpoint.hpp): plain values and arrays appended in a
// fixed order, each array preceded by its length. Native byte order: a checkpoint is read back
// by the same build on the same machine kind, to continue a run.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace buoy {

class StateWriter {
  public:
    template <class T>
    void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    template <class T, class A>
    void array(const std::vector<T, A>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        value(uint64_t(v.size()));
        if (!v.empty())  // an empty vector's data() may be null
            bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    // A block of bytes, its length first (as an array of char).
    void block(const std::string& b) {
        value(uint64_t(b.size()));
        bytes_.append(b);
    }
    const std::string& bytes() const { return bytes_; }

  private:
    std::string bytes_;
};

// Throws std::runtime_error("truncated") when the bytes run out before a read.
class StateReader {
  public:
    explicit StateReader(std::string_view bytes) : bytes_(bytes) {}
    template <class T>
    T value() {
        static_assert(std::is_trivially_copyable_v<T>);
        T v;
        take(&v, sizeof v);
        return v;
    }
    template <class T>
    void value(T& v) {
        v = value<T>();
    }
    template <class T, class A>
    void array(std::vector<T, A>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const uint64_t n = value<uint64_t>();
        if (n > (bytes_.size() - at_) / sizeof(T)) throw std::runtime_error("truncated");
        v.resize(size_t(n));
        take(v.data(), size_t(n) * sizeof(T));
    }
    void block(std::string& b) {
        const uint64_t n = value<uint64_t>();
        if (n > bytes_.size() - at_) throw std::runtime_error("truncated");
        b.assign(bytes_.substr(at_, size_t(n)));
        at_ += size_t(n);
    }
    bool at_end() const { return at_ == bytes_.size(); }
    // The bytes not read yet.
    std::string_view rest() const { return bytes_.substr(at_); }

  private:
    void take(void* out, size_t n) {
        if (n == 0) return;  // out may be an empty vector's null data()
        if (n > bytes_.size() - at_) throw std::runtime_error("truncated");
        std::memcpy(out, bytes_.data() + at_, n);
        at_ += n;
    }
    std::string_view bytes_;
    size_t at_ = 0;
};

}  // namespace buoy
