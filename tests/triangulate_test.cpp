// Ear clipping of polygon faces: triangles that tile the polygon exactly (total area
// equal, each inside it, same winding), for concave, collinear, repeated-vertex,
// tilted and very large polygons.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "scene/triangulate.h"

namespace rt {
namespace {

using Poly2 = std::vector<glm::dvec2>;
using Tris = std::vector<std::array<uint32_t, 3>>;

double signedArea(const Poly2& p) {
    double a = 0.0;
    for (size_t i = 0; i < p.size(); ++i) {
        const glm::dvec2 &u = p[i], &v = p[(i + 1) % p.size()];
        a += u.x * v.y - v.x * u.y;
    }
    return 0.5 * a;
}

double triangleArea(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

// Even-odd rule.
bool inside(const Poly2& p, const glm::dvec2& q) {
    bool in = false;
    for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
        if ((p[i].y > q.y) != (p[j].y > q.y) &&
            q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x)
            in = !in;
    return in;
}

// The polygon placed in a tilted plane far from the origin, as an OBJ face might be.
std::vector<Vec3> embed(const Poly2& p) {
    const DVec3 origin(100.0, -50.0, 20.0);
    const DVec3 u = glm::normalize(DVec3(1.0, 0.3, -0.2));
    const DVec3 v = glm::normalize(glm::cross(DVec3(0.2, -0.4, 1.0), u));
    std::vector<Vec3> out;
    for (const glm::dvec2& q : p) out.push_back(Vec3(origin + q.x * u + q.y * v));
    return out;
}

std::vector<Vec3> flat(const Poly2& p) {
    std::vector<Vec3> out;
    for (const glm::dvec2& q : p) out.emplace_back(float(q.x), float(q.y), 0.0f);
    return out;
}

// Triangulates p (counter-clockwise), in the xy plane or tilted, and checks the tiling
// in p's own coordinates.
void checkTiling(const Poly2& p, bool tilted) {
    Tris tris;
    REQUIRE(triangulatePolygon(tilted ? embed(p) : flat(p), tris));
    REQUIRE(tris.size() == p.size() - 2);
    const double area = signedArea(p);
    REQUIRE(area > 0.0);
    double sum = 0.0;
    const double tolerance = 1e-4 * area;
    for (const auto& t : tris) {
        for (const uint32_t i : t) REQUIRE(i < p.size());
        const double a = triangleArea(p[t[0]], p[t[1]], p[t[2]]);
        CHECK(a >= -tolerance / double(p.size()));  // same winding as the polygon
        sum += a;
        if (a > tolerance / double(p.size())) CHECK(inside(p, (p[t[0]] + p[t[1]] + p[t[2]]) / 3.0));
    }
    CHECK(sum == doctest::Approx(area).epsilon(1e-4));
}

Poly2 star(size_t points, double inner, double outer) {
    Poly2 p;
    for (size_t i = 0; i < 2 * points; ++i) {
        const double a = kPi * double(i) / double(points);
        const double r = (i % 2) ? inner : outer;
        p.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return p;
}

}  // namespace

TEST_CASE("ear clipping: concave polygons tile exactly") {
    const Poly2 lShape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    const Poly2 uShape = {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    const Poly2 comb = {{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3},
                        {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    // A reflex vertex right next to a long diagonal: a fan from vertex 0 would leave the shape.
    const Poly2 arrow = {{0, 0}, {4, 2}, {0, 4}, {1, 2}};
    for (const bool tilted : {false, true}) {
        CAPTURE(tilted);
        checkTiling(lShape, tilted);
        checkTiling(uShape, tilted);
        checkTiling(comb, tilted);
        checkTiling(arrow, tilted);
        checkTiling(star(5, 0.4, 1.0), tilted);
        checkTiling(star(12, 0.9, 1.0), tilted);
    }
}

TEST_CASE("ear clipping: a fan would be wrong, ears are not") {
    // From vertex 0 the diagonal to vertex 2 passes outside this polygon.
    const Poly2 p = {{0, 0}, {2, 1}, {4, 0}, {4, 4}, {0, 4}};
    const Poly2 q = {{2, 1}, {4, 0}, {4, 4}, {0, 4}, {0, 0}};  // same shape, other start
    checkTiling(p, false);
    checkTiling(q, false);
}

TEST_CASE("ear clipping: collinear and repeated vertices") {
    const Poly2 midpoints = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
    const Poly2 repeated = {{0, 0}, {1, 0}, {1, 0}, {1, 1}, {1, 1}, {0, 1}};
    const Poly2 lWithMidpoints = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1.5, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 1}};
    for (const bool tilted : {false, true}) {
        checkTiling(midpoints, tilted);
        checkTiling(repeated, tilted);
        checkTiling(lWithMidpoints, tilted);
    }
}

TEST_CASE("ear clipping: random star-shaped polygons") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> radius(0.2, 1.0);
    for (int round = 0; round < 40; ++round) {
        const size_t n = 4 + size_t(rng() % 120);
        Poly2 p;
        for (size_t i = 0; i < n; ++i) {
            const double a = 2.0 * kPi * double(i) / double(n);
            const double r = radius(rng);
            p.emplace_back(r * std::cos(a), r * std::sin(a));
        }
        CAPTURE(n);
        checkTiling(p, round % 2 == 1);
    }
}

TEST_CASE("ear clipping: faces over 255 vertices (more than tinyobjloader counts)") {
    checkTiling(star(150, 0.5, 1.0), true);
}

TEST_CASE("ear clipping: triangles keep the polygon's winding, clockwise too") {
    const std::vector<Vec3> cw = {{0, 0, 0}, {0, 2, 0}, {1, 2, 0}, {1, 1, 0}, {2, 1, 0}, {2, 0, 0}};
    Tris tris;
    REQUIRE(triangulatePolygon(cw, tris));
    REQUIRE(tris.size() == 4);
    float total = 0.0f;
    for (const auto& t : tris) {
        const Vec3 n = glm::cross(cw[t[1]] - cw[t[0]], cw[t[2]] - cw[t[0]]);
        CHECK(n.z <= 0.0f);  // clockwise seen from +z: the face's normal is -z
        total += -0.5f * n.z;
    }
    CHECK(total == doctest::Approx(3.0f));
}

TEST_CASE("ear clipping: degenerate polygons give degenerate triangles, never a crash") {
    const std::vector<Vec3> line = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {1.5f, 1.5f, 1.5f}};
    Tris tris;
    REQUIRE(triangulatePolygon(line, tris));
    CHECK(tris.size() == 3);
    for (const auto& t : tris)
        CHECK(glm::length(glm::cross(line[t[1]] - line[t[0]], line[t[2]] - line[t[0]])) == 0.0f);

    const std::vector<Vec3> samePoint(7, Vec3(1.0f, 2.0f, 3.0f));
    tris.clear();
    REQUIRE(triangulatePolygon(samePoint, tris));
    CHECK(tris.size() == 5);

    const std::vector<Vec3> bowTie = {{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 2, 0}, {1, 3, 0}};
    tris.clear();
    REQUIRE(triangulatePolygon(bowTie, tris));
    CHECK(tris.size() == 3);
    for (const auto& t : tris)
        for (const uint32_t i : t) CHECK(i < bowTie.size());

    tris.clear();
    REQUIRE(triangulatePolygon({{0, 0, 0}, {1, 0, 0}}, tris));
    CHECK(tris.empty());
}

TEST_CASE("ear clipping: a million-vertex convex face is linear, a big concave one refused") {
    const size_t n = 1000000;
    std::vector<Vec3> circle;
    for (size_t i = 0; i < n; ++i) {
        const double a = 2.0 * kPi * double(i) / double(n);
        circle.emplace_back(float(std::cos(a)), float(std::sin(a)), 0.0f);
    }
    Tris tris;
    REQUIRE(triangulatePolygon(circle, tris));
    REQUIRE(tris.size() == n - 2);
    double area = 0.0;
    for (const auto& t : tris)
        area += 0.5 * double(glm::cross(circle[t[1]] - circle[t[0]], circle[t[2]] - circle[t[0]]).z);
    CHECK(area == doctest::Approx(double(kPi)).epsilon(1e-5));

    tris.assign(1, {7, 7, 7});
    CHECK_FALSE(triangulatePolygon(flat(star(kMaxEarClipVertices, 0.5, 1.0)), tris));
    CHECK(tris.size() == 1);  // nothing appended

    // A pentagram turns left at every vertex but winds twice: not convex.
    std::vector<Vec3> pentagram;
    for (size_t i = 0; i < kMaxEarClipVertices + 5; ++i) {
        const double a = 4.0 * kPi * double(i) / double(kMaxEarClipVertices + 5);
        pentagram.emplace_back(float(std::cos(a)), float(std::sin(a)), 0.0f);
    }
    tris.clear();
    CHECK_FALSE(triangulatePolygon(pentagram, tris));
}

TEST_CASE("ear clipping: the largest concave face allowed is done in reasonable time") {
    const Poly2 p = star(kMaxEarClipVertices / 2, 0.5, 1.0);
    REQUIRE(p.size() == kMaxEarClipVertices);
    checkTiling(p, false);
}

}  // namespace rt
