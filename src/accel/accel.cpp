#include "accel/accel.h"

#include <cstdlib>

#include "accel/binary_bvh.h"
#include "accel/instance_accel.h"
#include "accel/wide_bvh.h"
#include "scene/input_error.h"

namespace rt {

// Measured in bench/rays (bench/README.md, "Ray kernels"): the wide layouts beat
// the binary tree about 2-5x, and float boxes beat quantized ones by up to 16%
// (the dequantization costs more than the node bytes it saves).
constexpr AccelLayout kDefaultLayout = AccelLayout::wideFloat;

PacketMask Accel::queryableLanes(const RayPacket& rays, PacketMask active) {
    PacketMask usable = 0;
    for (int lane = 0; lane < kPacketSize; ++lane) {
        if ((active >> lane & 1u) && queryable(rays.ray(lane))) usable |= 1u << lane;
    }
    return usable;
}

PacketMask Accel::closestHitPacket(const RayPacket& rays, PacketMask active, HitPacket& hits) const {
    PacketMask found = 0;
    for (int lane = 0; lane < kPacketSize; ++lane) {
        Hit hit;
        if ((active >> lane & 1u) && closestHit(rays.ray(lane), hit)) {
            hits.set(lane, hit);
            found |= 1u << lane;
        }
    }
    return found;
}

PacketMask Accel::anyHitPacket(const RayPacket& rays, PacketMask active) const {
    PacketMask blocked = 0;
    for (int lane = 0; lane < kPacketSize; ++lane) {
        if ((active >> lane & 1u) && anyHit(rays.ray(lane))) blocked |= 1u << lane;
    }
    return blocked;
}

const char* accelLayoutName(AccelLayout layout) {
    switch (layout) {
    case AccelLayout::binary: return "binary";
    case AccelLayout::wideFloat: return "float";
    case AccelLayout::wideQuantized: return "quantized";
    }
    return "?";
}

std::optional<AccelLayout> parseAccelLayout(const std::string& name) {
    for (AccelLayout layout : kAccelLayouts) {
        if (name == accelLayoutName(layout)) return layout;
    }
    return std::nullopt;
}

AccelLayout defaultAccelLayout() {
    const char* env = std::getenv("RT_BVH_LAYOUT");
    if (env == nullptr) return kDefaultLayout;
    const std::optional<AccelLayout> layout = parseAccelLayout(env);
    if (!layout) {
        throw InputError(std::string("RT_BVH_LAYOUT=") + env + ": not one of binary, float, quantized");
    }
    return *layout;
}

std::unique_ptr<Accel> buildAccel(const Scene& scene) { return buildAccel(scene, defaultAccelLayout()); }

std::unique_ptr<Accel> buildAccel(const Scene& scene, AccelLayout layout) {
    if (!scene.instances.empty()) return buildInstanceAccel(scene, layout);
    return buildFlatAccel(scene, layout);
}

std::unique_ptr<Accel> buildFlatAccel(const Scene& scene, AccelLayout layout) {
    switch (layout) {
    case AccelLayout::binary: return buildBinaryBvh(scene);
    case AccelLayout::wideFloat: return buildWideBvh(scene, WideNodeKind::floatBoxes);
    case AccelLayout::wideQuantized: return buildWideBvh(scene, WideNodeKind::quantizedBoxes);
    }
    return nullptr;
}

}  // namespace rt
