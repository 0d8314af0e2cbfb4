#include "sph/emitter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace buoy {

Emitter::Emitter(const EmitterDef& def, float spacing, const std::vector<ObstacleDef>& obstacles)
    : def_(def), spacing_(spacing) {
    const glm::vec3 d = glm::normalize(def.direction);
    const glm::vec3 helper = std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 u = glm::normalize(glm::cross(d, helper));
    const glm::vec3 w = glm::cross(d, u);
    const int n = int(std::floor(def.radius / spacing));
    for (int a = -n; a <= n; ++a) {
        for (int b = -n; b <= n; ++b) {
            const float ua = float(a) * spacing, wb = float(b) * spacing;
            if (ua * ua + wb * wb > def.radius * def.radius) continue;
            const glm::vec3 offset = ua * u + wb * w;
            if (!inside_any(obstacles, def.position + offset)) disc_.push_back(offset);
        }
    }
    layer_gap_ = def.rate > 0.0 && !disc_.empty()
                     ? double(def.speed) * double(disc_.size()) / def.rate
                     : double(spacing);
}

void Emitter::extend(long particles, double time) {
    def_.start = std::min(def_.start, time);
    def_.stop = std::numeric_limits<double>::infinity();
    def_.max_particles = std::max(def_.max_particles, emitted_) + particles;
}

long Emitter::emit(double time, double dt, FluidState& fluid) {
    if (time + dt <= def_.start || time >= def_.stop || emitted_ >= def_.max_particles) return 0;
    const glm::vec3 d = glm::normalize(def_.direction);
    travelled_ += double(def_.speed) * dt;
    long added = 0;
    while (travelled_ >= layer_gap_ && emitted_ < def_.max_particles) {
        travelled_ -= layer_gap_;
        // The layer was released `travelled_` ago: place it that far down the stream.
        const glm::vec3 base = def_.position + float(travelled_) * d;
        const glm::vec3 v = def_.speed * d;
        for (const glm::vec3& offset : disc_) {
            if (emitted_ >= def_.max_particles) break;
            const glm::vec3 p = base + offset;
            fluid.add(p.x, p.y, p.z, v.x, v.y, v.z);
            ++emitted_, ++added;
        }
    }
    return added;
}

void Emitter::save(StateWriter& out) const {
    out.value(def_.start), out.value(def_.stop), out.value(def_.max_particles);
    out.value(travelled_), out.value(emitted_);
}

void Emitter::restore(StateReader& in) {
    in.value(def_.start), in.value(def_.stop), in.value(def_.max_particles);
    in.value(travelled_), in.value(emitted_);
}

}  // namespace buoy
