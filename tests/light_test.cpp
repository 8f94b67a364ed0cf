// Light selection by power and light-sampling densities.
#include <doctest/doctest.h>

#include "core/rng.h"
#include "light/light_set.h"
#include "scene/surface.h"

namespace rt {
namespace {

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983).
double triangleSolidAngle(DVec3 a, DVec3 b, DVec3 c) {
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double num = glm::dot(a, glm::cross(b, c));
    const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2.0 * std::fabs(std::atan2(num, den));
}

Scene twoTriangleLights() {
    Scene s;
    Material dim, bright;
    dim.ke = Spectrum(1.0f);
    bright.ke = Spectrum(3.0f, 3.0f, 3.0f);
    s.addMaterial(dim);
    s.addMaterial(bright);
    s.positions = {Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(0, 1, 1),   // faces -z toward the origin
                   Vec3(2, 0, 0.5f), Vec3(2, 1, 0.5f), Vec3(2, 0, 1.5f)};
    Triangle t0{{0, 2, 1}};
    t0.material = 0;
    Triangle t1{{3, 5, 4}};
    t1.material = 1;
    s.addTriangle(t0);
    s.addTriangle(t1);
    return s;
}

TEST_CASE("lights are picked in proportion to their power") {
    Scene s = twoTriangleLights();
    const LightSet lights(s);
    REQUIRE(lights.size() == 2);
    const double p0 = areaLightPower(s.materials[0], primitiveArea(s, 0));
    const double p1 = areaLightPower(s.materials[1], primitiveArea(s, 1));
    CHECK(lights.selectionProbability(0, Vec3(0.0f)) == doctest::Approx(p0 / (p0 + p1)));
    CHECK(lights.selectionProbability(1, Vec3(0.0f)) == doctest::Approx(p1 / (p0 + p1)));
    CHECK(areaLightPower(s.materials[0], 2.0f) == doctest::Approx(kPi * 2.0));
}

TEST_CASE("area light sampling: pdf matches pdfArea, and E[1/pdf] is the solid angle") {
    Scene s = twoTriangleLights();
    s.triangles.pop_back();  // one light: the solid angle estimate needs a single source
    for (const TriangleSampling mode : {TriangleSampling::Adaptive, TriangleSampling::SolidAngle, TriangleSampling::Area}) {
        INFO(int(mode));
        const LightSet lights(s, LightSelection::Power, mode);
        const Vec3 origin(0.0f);
        Rng rng(7, 0, 0);
        const int n = 200000;
        double sum = 0.0, sum2 = 0.0;
        for (int i = 0; i < n; ++i) {
            LightSample ls;
            REQUIRE(lights.sample(origin, rng.next1D(), Vec2(rng.next1D(), rng.next1D()), ls));
            CHECK(!ls.delta);
            // The density of the same point computed the way a BSDF-sampled hit would.
            const float pdfHit = lights.pdfArea(0, origin, ls.target, Vec3(0, 0, -1));
            if (i < 100) CHECK(pdfHit == doctest::Approx(ls.pdf).epsilon(1e-4));
            sum += 1.0 / ls.pdf;
            sum2 += 1.0 / (double(ls.pdf) * ls.pdf);
        }
        const double mean = sum / n;
        const double se = std::sqrt((sum2 / n - mean * mean) / n);
        const double omega = triangleSolidAngle(DVec3(-1, -1, 1), DVec3(1, -1, 1), DVec3(0, 1, 1));
        INFO(mean << " +- " << se << " vs " << omega);
        // By solid angle every 1/pdf is the float solid angle (variance 0): allow its rounding.
        CHECK(std::fabs(mean - omega) < 5.0 * se + (lights.sphericalSolidAngle(0, origin) > 0.0f ? 1e-6 * omega : 0.0));
        CHECK((lights.sphericalSolidAngle(0, origin) > 0.0f) == (mode != TriangleSampling::Area));
    }
}

TEST_CASE("coplanar overlapping emitters: light sampling counts their surface once, pdfArea is its density") {
    // The square [-1,1]^2 at z = 1 cut along one diagonal and again along the other (two
    // emitters over every point), and a neighbour square [1,3] x [-1,1] sharing an edge
    // (touching, not overlapping). All face the origin.
    Scene s;
    Material light;
    light.ke = Spectrum(1.0f);
    s.addMaterial(light);
    s.positions = {Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(1, 1, 1), Vec3(-1, 1, 1), Vec3(3, -1, 1), Vec3(3, 1, 1)};
    auto facingOrigin = [&](uint32_t a, uint32_t b, uint32_t c) {
        const Vec3 n = glm::cross(s.positions[b] - s.positions[a], s.positions[c] - s.positions[a]);
        REQUIRE(s.addTriangle(n.z < 0.0f ? Triangle{{a, b, c}} : Triangle{{a, c, b}}));
    };
    facingOrigin(0, 1, 2);  // diagonal 0-2
    facingOrigin(0, 2, 3);
    facingOrigin(0, 1, 3);  // diagonal 1-3
    facingOrigin(1, 2, 3);
    facingOrigin(1, 4, 5);  // the neighbour
    facingOrigin(1, 5, 2);
    const LightSet lights(s);
    REQUIRE(lights.size() == 6);
    const Vec3 origin(0.0f);
    Rng rng(9, 0, 0);
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0;
    int checked = 0;
    for (int i = 0; i < n; ++i) {
        LightSample ls;
        if (!lights.sample(origin, rng.next1D(), Vec2(rng.next1D(), rng.next1D()), ls)) continue;
        sum += 1.0 / ls.pdf;
        sum2 += 1.0 / (double(ls.pdf) * ls.pdf);
        // Whichever emitter a ray toward the point hits, its density is the sample's.
        const DVec3 q = DVec3(ls.wi) / double(ls.wi.z);
        for (uint32_t prim = 0; prim < 6 && i < 2000; ++prim) {
            const Triangle& t = s.triangles[prim];
            const DVec3 a(s.positions[t.v[0]]), b(s.positions[t.v[1]]), c(s.positions[t.v[2]]);
            const double e0 = glm::cross(c - b, q - b).z, e1 = glm::cross(a - c, q - c).z, e2 = glm::cross(b - a, q - a).z;
            const double margin = 1e-4;  // well inside: away from the diagonals and edges
            if (!((e0 < -margin && e1 < -margin && e2 < -margin) || (e0 > margin && e1 > margin && e2 > margin))) continue;
            CHECK(lights.pdfArea(prim, origin, Vec3(q), Vec3(0, 0, -1)) == doctest::Approx(ls.pdf).epsilon(1e-4));
            ++checked;
        }
    }
    const double mean = sum / n;
    const double se = std::sqrt((sum2 / n - mean * mean) / n);
    // The solid angle of the union: each point counted once (twice without the fix).
    const DVec3 q0(-1, -1, 1), q1(1, -1, 1), q2(1, 1, 1), q3(-1, 1, 1), q4(3, -1, 1), q5(3, 1, 1);
    const double omega = triangleSolidAngle(q0, q1, q2) + triangleSolidAngle(q0, q2, q3) +
                         triangleSolidAngle(q1, q4, q5) + triangleSolidAngle(q1, q5, q2);
    INFO(mean << " +- " << se << " vs " << omega);
    CHECK(std::fabs(mean - omega) < 5.0 * se);
    CHECK(checked > 1000);
}

TEST_CASE("an emitter is not seen from behind, unless two-sided") {
    Scene s = twoTriangleLights();
    s.triangles.pop_back();
    const Vec3 behind(0.0f, 0.0f, 2.0f);
    {
        const LightSet lights(s);
        LightSample ls;
        CHECK_FALSE(lights.sample(behind, 0.5f, Vec2(0.3f, 0.3f), ls));
    }
    s.materials[0].twoSidedEmission = true;
    const LightSet lights(s);
    LightSample ls;
    CHECK(lights.sample(behind, 0.5f, Vec2(0.3f, 0.3f), ls));
}

TEST_CASE("point, directional and background lights") {
    Scene s;
    s.addMaterial(Material{});
    s.pointLights.push_back({Vec3(0, 0, 2), Spectrum(4.0f)});
    s.directionalLights.push_back({Vec3(0, 0, -1), Spectrum(1.0f)});
    s.background = Spectrum(0.5f);
    s.positions = {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0)};
    s.addTriangle({{0, 1, 2}});
    const LightSet lights(s);
    REQUIRE(lights.size() == 3);
    Rng rng(3, 0, 0);
    int point = 0, directional = 0, background = 0;
    for (int i = 0; i < 3000; ++i) {
        LightSample ls;
        REQUIRE(lights.sample(Vec3(0.0f), rng.next1D(), Vec2(rng.next1D(), rng.next1D()), ls));
        if (ls.delta && ls.finite) {
            ++point;
            CHECK(ls.emitted.x == doctest::Approx(1.0f));  // I / d^2 = 4 / 4
        } else if (ls.delta) {
            ++directional;
            CHECK(ls.wi.z == doctest::Approx(1.0f));
        } else {
            ++background;
            CHECK(ls.pdf == doctest::Approx(lights.pdfBackground(ls.wi)));
        }
    }
    CHECK(point > 0);
    CHECK(directional > 0);
    CHECK(background > 0);
}

}  // namespace
}  // namespace rt
