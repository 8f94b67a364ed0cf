// The baseline methods of the lecture (local, whitted, distributed, pt-uniform) against
// pt-mis where the two solve the same equation, and against analytic answers.
#include <doctest/doctest.h>

#include "render_harness.h"

namespace rt {
namespace {

test::Rendered renderWith(const Scene& scene, const char* integrator, int spp, IntegratorSettings settings = {},
                          uint64_t seed = 1) {
    test::RenderJob job;
    job.integrator = integrator;
    job.integratorSettings = settings;
    job.spp = spp;
    job.seed = seed;
    job.threads = 2;
    return test::renderScene(scene, job);
}

IntegratorSettings maxDepth(int depth) {
    IntegratorSettings s;
    s.maxDepth = depth;
    return s;
}

IntegratorSettings withShadows(bool shadows) {
    IntegratorSettings s;
    s.shadows = shadows;
    return s;
}

IntegratorSettings withLightSamples(int n) {
    IntegratorSettings s;
    s.lightSamples = n;
    return s;
}

// Mean over pixels and channels of the squared difference of two renders with
// different seeds: twice the per-pixel variance of the estimator.
double noise(const Scene& scene, const char* integrator, int spp, const IntegratorSettings& settings) {
    const std::vector<float> a = renderWith(scene, integrator, spp, settings, 1).film.resolve();
    const std::vector<float> b = renderWith(scene, integrator, spp, settings, 2).film.resolve();
    double sum = 0.0;
    for (size_t i = 0; i < a.size(); ++i) sum += sqr(a[i] - b[i]);
    return sum / double(a.size());
}

void addQuad(Scene& s, const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, uint32_t material) {
    const uint32_t base = uint32_t(s.positions.size());
    for (const Vec3& p : {p0, p1, p2, p3}) s.positions.push_back(p);
    s.addTriangle({{base, base + 1, base + 2}, material});
    s.addTriangle({{base, base + 2, base + 3}, material});
}

// A scene where Whitted ray tracing and path tracing solve the same equation. One diffuse
// surface, a wall in a plane y = const facing -y, lit by a point light; everything else is
// ideal: a mirror floor and a glass slab (two horizontal faces 0.3 apart, open at its
// ends) in front of the wall's left half. Every face but the wall's is horizontal, and a
// horizontal face, reflecting or refracting, keeps the sign of a ray's y: a ray leaving
// the wall (y < 0 side) never comes back to it. So the wall receives no indirect light,
// the point light cannot be reached by any sampled ray (no caustics for either method),
// and the image is emission-free paths camera -> (mirror|glass)* -> wall -> light for both.
Scene wallMirrorGlass() {
    Scene s;
    s.name = "wall-mirror-glass";
    Material wall;
    wall.kd = Spectrum(0.8f, 0.5f, 0.3f);
    Material mirror;
    mirror.km = Spectrum(0.9f);
    Material glass;
    glass.km = Spectrum(1.0f);
    glass.ior = 1.5f;
    const uint32_t wallId = s.addMaterial(wall), mirrorId = s.addMaterial(mirror), glassId = s.addMaterial(glass);
    // Counter-clockwise seen from the side the normal points to.
    addQuad(s, {-1, 0, 0}, {-1, 0, 2}, {1, 0, 2}, {1, 0, 0}, wallId);                   // normal -y
    addQuad(s, {-20, -20, 0}, {20, -20, 0}, {20, 20, 0}, {-20, 20, 0}, mirrorId);       // normal +z
    addQuad(s, {-2, -20, 0.9f}, {0, -20, 0.9f}, {0, -0.2f, 0.9f}, {-2, -0.2f, 0.9f}, glassId);  // +z
    addQuad(s, {-2, -20, 0.6f}, {-2, -0.2f, 0.6f}, {0, -0.2f, 0.6f}, {0, -20, 0.6f}, glassId);  // -z
    s.pointLights.push_back({Vec3(-0.3f, -0.8f, 0.35f), Spectrum(1.0f)});
    s.camera.eye = Vec3(0.3f, -4.0f, 1.3f);
    s.camera.forward = Vec3(0.0f, 0.0f, 0.6f) - s.camera.eye;
    // Moved off the coordinate planes, where a face's rounding-error bound across it is
    // zero and the ray offset must come from elsewhere (core/spawn.h): this test is about
    // the methods, not about that.
    const Vec3 shift(0.3f, 0.4f, 0.2f);
    for (Vec3& p : s.positions) p += shift;
    s.pointLights[0].position += shift;
    s.camera.eye += shift;
    s.camera.up = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.vfovDegrees = 40.0f;
    s.camera.width = s.camera.height = 32;
    s.cameraSet = true;
    return s;
}

// A soft shadow and nothing else in view: a camera under a square occluder looks down at
// a diffuse floor lit by a square area light above the occluder. The image has no edges,
// so its per-pixel variance is that of the light sampling, not of the pixel jitter.
Scene softShadow() {
    Scene s;
    s.name = "soft-shadow";
    Material floor;
    floor.kd = Spectrum(0.5f);
    Material light;
    light.ke = Spectrum(5.0f);
    const uint32_t floorId = s.addMaterial(floor), lightId = s.addMaterial(light);
    addQuad(s, {-5, -5, 0.1f}, {5, -5, 0.1f}, {5, 5, 0.1f}, {-5, 5, 0.1f}, floorId);                  // normal +z
    addQuad(s, {-0.3f, -0.3f, 1.1f}, {0.3f, -0.3f, 1.1f}, {0.3f, 0.3f, 1.1f}, {-0.3f, 0.3f, 1.1f}, floorId);
    addQuad(s, {-0.5f, -0.5f, 2.1f}, {-0.5f, 0.5f, 2.1f}, {0.5f, 0.5f, 2.1f}, {0.5f, -0.5f, 2.1f}, lightId);  // -z
    s.camera.eye = Vec3(0.05f, 0.03f, 0.6f);
    s.camera.forward = Vec3(0.0f, 0.0f, -1.0f);
    s.camera.up = Vec3(0.0f, 1.0f, 0.0f);
    s.camera.vfovDegrees = 90.0f;
    s.camera.width = s.camera.height = 32;
    s.cameraSet = true;
    return s;
}

// Every lobe in one material, and a light it sees directly only: a floor that is diffuse,
// Phong and mirror at once (kd 0.1, ks 0.4, n 30, km 0.2) under a square area light, with a
// black occluder casting a soft shadow. The floor sees nothing but the light, the black
// occluder and the black background, so every method that counts direct light on diffuse
// and Phong lobes and the light seen in the mirror lobe (distributed, pt-uniform) solves
// the same equation as pt-mis here.
Scene lobesUnderLight() {
    Scene s;
    s.name = "lobes-under-light";
    Material floor;
    floor.kd = Spectrum(0.1f, 0.1f, 0.05f);
    floor.ks = Spectrum(0.4f);
    floor.ns = 30.0f;
    floor.km = Spectrum(0.2f);
    Material black;
    Material light;
    light.ke = Spectrum(4.0f);
    const uint32_t floorId = s.addMaterial(floor), blackId = s.addMaterial(black), lightId = s.addMaterial(light);
    addQuad(s, {-5, -5, 0.1f}, {5, -5, 0.1f}, {5, 5, 0.1f}, {-5, 5, 0.1f}, floorId);  // normal +z
    addQuad(s, {0.2f, -0.3f, 1.1f}, {0.8f, -0.3f, 1.1f}, {0.8f, 0.3f, 1.1f}, {0.2f, 0.3f, 1.1f}, blackId);
    addQuad(s, {-0.5f, -0.5f, 2.1f}, {-0.5f, 0.5f, 2.1f}, {0.5f, 0.5f, 2.1f}, {0.5f, -0.5f, 2.1f}, lightId);  // -z
    s.camera.eye = Vec3(0.1f, -3.0f, 1.4f);
    s.camera.forward = Vec3(0.0f, 0.0f, -0.3f) - s.camera.eye;
    s.camera.up = Vec3(0.0f, 0.0f, 1.0f);
    s.camera.vfovDegrees = 50.0f;
    s.camera.width = s.camera.height = 32;
    s.cameraSet = true;
    return s;
}

// Small lights far from a diffuse floor, where one point at the centre is a close stand-in
// for the whole light: a tilted emitting square of side 0.1 (two triangles) and an
// emitting sphere of radius 0.05, both about 1.5 above the floor. For the sphere, Le pi r^2
// as a point intensity gives the exact irradiance; for the square, the error of the centre
// rule is second order in side / distance, about 1e-3 here.
Scene smallLights() {
    Scene s;
    s.name = "small-lights";
    Material floor;
    floor.kd = Spectrum(0.7f, 0.6f, 0.5f);
    Material light;
    light.ke = Spectrum(300.0f, 200.0f, 100.0f);
    const uint32_t floorId = s.addMaterial(floor), lightId = s.addMaterial(light);
    addQuad(s, {-5, -5, 0.1f}, {5, -5, 0.1f}, {5, 5, 0.1f}, {-5, 5, 0.1f}, floorId);  // normal +z
    // Facing down and toward +x (normal (0.6, 0, -0.8)).
    const Vec3 c(-0.6f, 0.2f, 1.6f), u(0.05f * 0.8f, 0.0f, 0.05f * 0.6f), v(0.0f, 0.05f, 0.0f);
    addQuad(s, c - u - v, c - u + v, c + u + v, c + u - v, lightId);
    s.spheres.push_back({Vec3(0.7f, -0.1f, 1.7f), 0.05f, lightId});
    s.camera.eye = Vec3(0.05f, -0.1f, 1.2f);
    s.camera.forward = Vec3(0.0f, 0.0f, -1.0f);
    s.camera.up = Vec3(0.0f, 1.0f, 0.0f);
    s.camera.vfovDegrees = 90.0f;
    s.camera.width = s.camera.height = 32;
    s.cameraSet = true;
    return s;
}

TEST_CASE("methods: pt-uniform agrees with pt-mis") {
    // Both unbiased for the same equation: only the noise differs. The scenes cover area
    // lights (cornell), Phong, mirror and glass (cornell-area-spheres), a point light
    // (cornell-point), and diffuse, Phong and mirror lobes in one material (lobes-under-light).
    for (const char* name : {"cornell", "cornell-area-spheres", "cornell-point"}) {
        const Scene scene = test::builtinScene(name, 32);
        const test::Rendered mis = renderWith(scene, "pt-mis", 64);
        const test::Rendered uniform = renderWith(scene, "pt-uniform", 256);
        test::checkQuadrantsAgree(mis.film, uniform.film, std::string(name) + ": pt-uniform vs pt-mis");
        CHECK(uniform.stats.dropped == 0);
    }
    const Scene scene = lobesUnderLight();
    const test::Rendered mis = renderWith(scene, "pt-mis", 256);
    const test::Rendered uniform = renderWith(scene, "pt-uniform", 256);
    test::checkRegionsAgree(mis.film, uniform.film, "lobes-under-light: pt-uniform vs pt-mis", 4);
}

TEST_CASE("methods: pt-uniform in the white furnace gives Le / (1 - rho)") {
    for (float rho : {0.5f, 0.9f}) {
        INFO("rho = " << rho);
        test::checkFurnaceMean(test::furnaceSphere(rho, 1.0f), "pt-uniform", 1.0 / (1.0 - rho), 64);
        test::checkFurnaceMean(test::furnaceBox(rho, 0.5f), "pt-uniform", 0.5 / (1.0 - rho), 64);
    }
}

TEST_CASE("methods: local with shadows equals pt-mis --max-depth 2 for point and directional lights") {
    // Both are emission + sum over delta lights of f cos E V at the camera hit: the
    // reflection integral for point sources is a sum (lecture sec. 3). Mirrors and glass
    // are black in both (no direct part). pt-mis's depth-2 ray finds no emitter: none exists.
    for (const char* name : {"cornell-point", "cornell-sun"}) {
        const Scene scene = test::builtinScene(name, 32);
        const test::Rendered mis = renderWith(scene, "pt-mis", 16, maxDepth(2));
        const test::Rendered shadowed = renderWith(scene, "local", 16, withShadows(true));
        test::checkRegionsAgree(mis.film, shadowed.film, std::string(name) + ": local --shadows vs pt-mis depth 2", 4);

        // Without shadow rays every term is counted whatever blocks it: never darker, and
        // brighter where the spheres cast shadows (same pixel positions: same seed).
        const test::Rendered unshadowed = renderWith(scene, "local", 16, withShadows(false));
        const std::vector<float> a = unshadowed.film.resolve(), b = shadowed.film.resolve();
        size_t darker = 0, brighter = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            darker += a[i] < b[i];
            brighter += a[i] > 1.01f * b[i] + 1e-6f;
        }
        INFO(name << ": " << brighter << " pixel channels brighter without shadows");
        CHECK(darker == 0);
        CHECK(brighter >= 30);
    }
}

TEST_CASE("methods: local and whitted take small area lights as points at their centres") {
    // See smallLights: pt-mis --max-depth 2 integrates the lights' areas, local and
    // whitted sum one point each; they agree to the centre rule's error (slack 0.2%).
    const Scene scene = smallLights();
    const test::Rendered mis = renderWith(scene, "pt-mis", 256, maxDepth(2));
    const test::Rendered local = renderWith(scene, "local", 1, withShadows(true));
    test::checkRegionsAgree(mis.film, local.film, "small-lights: local --shadows vs pt-mis depth 2", 4, 2e-3);
    // No mirror or glass: Whitted's recursion never starts; the same numbers as local.
    const test::Rendered whitted = renderWith(scene, "whitted", 1);
    test::checkRegionsAgree(local.film, whitted.film, "small-lights: whitted vs local --shadows", 4);
}

TEST_CASE("methods: whitted equals pt-mis where every diffuse hit sees only direct light") {
    // See wallMirrorGlass: the paths both count are the same. Whitted traces reflection and
    // refraction both, weighted by Fresnel; pt-mis picks one at random with those
    // probabilities. Same segment limit for both (Whitted's default is 10).
    const Scene scene = wallMirrorGlass();
    const test::Rendered mis = renderWith(scene, "pt-mis", 256, maxDepth(10));
    const test::Rendered whitted = renderWith(scene, "whitted", 64);  // its noise: the pixel jitter
    test::checkRegionsAgree(mis.film, whitted.film, "wall-mirror-glass: whitted vs pt-mis", 4);
    // It exercises the recursion: beyond one camera and one shadow ray per path.
    CHECK(whitted.stats.rays > 3 * whitted.stats.paths);
}

TEST_CASE("methods: distributed equals pt-mis --max-depth 2 on a diffuse scene lit by an area light") {
    // A diffuse lobe gets direct light only and spawns no ray: on an all-diffuse scene
    // distributed ray tracing is emission + direct light, the partial sum L_2.
    const Scene scene = test::builtinScene("cornell-area-diffuse", 32);
    const test::Rendered mis = renderWith(scene, "pt-mis", 64, maxDepth(2));
    for (int n : {1, 4}) {
        const test::Rendered distributed = renderWith(scene, "distributed", 64, withLightSamples(n));
        test::checkQuadrantsAgree(mis.film, distributed.film,
                                  "cornell-area-diffuse: distributed, " + std::to_string(n) + " light samples");
    }
    // In the furnace: Le + rho Le.
    test::checkFurnaceMean(test::furnaceSphere(0.5f, 1.0f), "distributed", 1.5, 32);
}

TEST_CASE("methods: distributed equals pt-mis where glossy and mirror lobes see the light directly") {
    // See lobesUnderLight. The Phong lobe sees the light through both the N light samples
    // and its reflected ray, combined by MIS (N samples against one): weights that do not
    // sum to one would show here, for any N and either heuristic.
    const Scene scene = lobesUnderLight();
    const test::Rendered mis = renderWith(scene, "pt-mis", 256);
    IntegratorSettings power = withLightSamples(8);
    power.mis = MisHeuristic::Power;
    for (const IntegratorSettings& settings : {withLightSamples(1), withLightSamples(8), power}) {
        const test::Rendered distributed = renderWith(scene, "distributed", settings.lightSamples == 1 ? 256 : 64, settings);
        test::checkRegionsAgree(mis.film, distributed.film,
                                "lobes-under-light: distributed, " + std::to_string(settings.lightSamples) +
                                    " light samples, " + (settings.mis == MisHeuristic::Power ? "power" : "balance"),
                                4);
    }
}

TEST_CASE("methods: distributed's image does not depend on the light sample count (mirror, glass)") {
    const Scene scene = test::builtinScene("cornell-area-spheres", 32);
    const test::Rendered one = renderWith(scene, "distributed", 64, withLightSamples(1));
    const test::Rendered eight = renderWith(scene, "distributed", 16, withLightSamples(8));
    test::checkQuadrantsAgree(one.film, eight.film, "cornell-area-spheres: distributed, 8 vs 1 light samples");
}

TEST_CASE("methods: more light samples reduce distributed's variance") {
    // Independent light samples: the variance of the soft shadow falls as 1/N.
    const Scene scene = softShadow();
    const double one = noise(scene, "distributed", 4, withLightSamples(1));
    const double sixteen = noise(scene, "distributed", 4, withLightSamples(16));
    INFO("per-pixel squared difference of two seeds: 1 sample " << one << ", 16 samples " << sixteen);
    CHECK(sixteen < 0.125 * one);
    CHECK(sixteen > 0.0);
}

}  // namespace
}  // namespace rt
