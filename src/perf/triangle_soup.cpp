#include "perf/triangle_soup.h"

#include "core/rng.h"

namespace rt::perf {

Scene triangleSoup(int count, uint64_t seed) {
    Scene scene;
    scene.materials.push_back(Material{"grey", Spectrum(0.5f)});
    Rng rng(seed, 0, 0);
    auto next3 = [&rng] {
        const float x = rng.next1D(), y = rng.next1D();
        return Vec3(x, y, rng.next1D());
    };
    while (scene.triangles.size() < static_cast<size_t>(count)) {
        const Vec3 center = next3();
        const uint32_t first = static_cast<uint32_t>(scene.positions.size());
        for (int i = 0; i < 3; ++i) scene.positions.push_back(center + 0.02f * (next3() - 0.5f));
        scene.addTriangle(Triangle{{first, first + 1, first + 2}});
    }
    return scene;
}

}  // namespace rt::perf
