// libFuzzer entry point over scene files (README.md, "Fuzzing"): clang only, configured
// with -DBUOY_FUZZ=ON. Its mutator (below) adds what byte-level mutations and a dictionary
// cannot make: arrays and objects nested thousands of levels deep, as the whole file or as
// the value of a key such as "bodies", and very long arrays and strings.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <string_view>

#include "exercise_scene.hpp"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

// A nesting depth: mostly about the loader's limit (256), now and then far beyond it.
size_t pick_depth(std::minstd_rand& rng) {
    static const size_t depths[] = {255, 256, 257, 300, 1000, 10000, 100000};
    return depths[rng() % std::size(depths)];
}

// `depth` levels of arrays or objects around `inner`.
std::string nest(std::minstd_rand& rng, size_t depth, std::string_view inner, size_t room) {
    const bool objects = rng() % 2 == 0;
    const std::string_view open = objects ? std::string_view(R"({"a":)") : "[";
    const std::string_view close = objects ? "}" : "]";
    depth = std::min(depth, room / (open.size() + close.size() + 1));
    std::string out;
    out.reserve(depth * (open.size() + close.size()) + inner.size());
    for (size_t k = 0; k < depth; ++k) out += open;
    out += inner;
    for (size_t k = 0; k < depth; ++k) out += close;
    return out;
}

// A value of `length` elements or characters: a long array of numbers or objects, or a long
// string.
std::string long_value(std::minstd_rand& rng, size_t length) {
    static const std::string_view elements[] = {"0", "1e308", R"({"name": "p", "type": "height"})",
                                                "[0, 0, 0]"};
    if (rng() % 3 == 0) return '"' + std::string(length, 'a' + char(rng() % 26)) + '"';
    const std::string_view element = elements[rng() % std::size(elements)];
    std::string out = "[";
    for (size_t k = 0; k < length; ++k) {
        if (k) out += ',';
        out += element;
    }
    return out + ']';
}

// Where a key's value starts ("solver": here), for a key the input has; npos when none.
size_t value_of_a_key(std::minstd_rand& rng, std::string_view text) {
    static const std::string_view keys[] = {R"("bodies")",   R"("fluid")",   R"("solver")",
                                            R"("emitters")", R"("probes")",  R"("container")",
                                            R"("name")",     R"("position")"};
    const std::string_view key = keys[rng() % std::size(keys)];
    const size_t at = text.find(key);
    if (at == std::string_view::npos) return at;
    const size_t colon = text.find(':', at + key.size());
    return colon == std::string_view::npos ? colon : colon + 1;
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size,
                                          unsigned int seed) {
    std::minstd_rand rng(seed);
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const unsigned choice = rng() % 8;
    std::string out;
    if (choice == 0) {
        // The whole file inside deep nesting.
        out = nest(rng, pick_depth(rng), text, max_size > size ? max_size - size : 0);
    } else if (choice <= 2) {
        // A key's value made deep (or long); the old value kept under another key, so the
        // rest of the file still reads.
        const size_t at = value_of_a_key(rng, text);
        if (at == std::string_view::npos) return LLVMFuzzerMutate(data, size, max_size);
        const size_t room = max_size > size + 16 ? max_size - size - 16 : 0;
        const std::string value =
            choice == 1 ? nest(rng, pick_depth(rng), "0", room)
                        : long_value(rng, std::min<size_t>(room / 32, 1 + rng() % 20000));
        out =
            std::string(text.substr(0, at)) + value + R"(, "was":)" + std::string(text.substr(at));
    } else if (choice == 3 && size > 0) {
        // A slice repeated: long arrays of whatever the slice holds (probes, blocks, digits).
        const size_t from = rng() % size;
        const size_t length = 1 + rng() % std::min<size_t>(size - from, 64);
        const size_t times = 1 + rng() % 2000;
        out = std::string(text.substr(0, from));
        for (size_t k = 0; k < times && out.size() + length < max_size; ++k)
            out += text.substr(from, length);
        out += text.substr(from);
    } else {
        return LLVMFuzzerMutate(data, size, max_size);
    }
    if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
    std::memcpy(data, out.data(), out.size());
    return out.size();
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    buoy::fuzz::exercise_scene(text, "fuzz.json");
    return 0;
}
