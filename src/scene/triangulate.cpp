#include "scene/triangulate.h"

#include <cmath>

namespace rt {

namespace {

using P2 = glm::dvec2;

// Twice the signed area of (a, b, c): positive when they turn counter-clockwise.
double area2(const P2& a, const P2& b, const P2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Ear tests (each a point-in-triangle test) one polygon may cost before we give up:
// well over what any sane face needs, and about a second of work.
constexpr uint64_t kWorkLimit = 200'000'000;

struct Projection {
    std::vector<P2> points;
    double coordError = 0.0;  // rounding error of one input coordinate, absolute
    bool hasPlane = true;     // false: zero Newell normal (collinear, or a symmetric bow tie)
};

// Projects the polygon onto the plane perpendicular to its Newell normal (Newell's
// method, as in Sutherland, Sproull & Schumacker 1974), oriented so the polygon winds
// counter-clockwise there. Centring first keeps the sums accurate far from the origin.
Projection project(const std::vector<Vec3>& polygon) {
    const size_t n = polygon.size();
    DVec3 centre(0.0);
    double maxAbs = 0.0;
    for (const Vec3& p : polygon) {
        centre += DVec3(p);
        maxAbs = std::fmax(maxAbs, double(maxComponent(glm::abs(p))));
    }
    centre /= double(n);
    DVec3 normal(0.0);
    for (size_t i = 0; i < n; ++i)
        normal += glm::cross(DVec3(polygon[i]) - centre, DVec3(polygon[(i + 1) % n]) - centre);
    const double length = glm::length(normal);
    Projection proj;
    proj.hasPlane = length > 0.0 && std::isfinite(length);
    const DVec3 w = proj.hasPlane ? normal / length : DVec3(0.0, 0.0, 1.0);
    const DVec3 helper = std::fabs(w.x) < 0.9 ? DVec3(1.0, 0.0, 0.0) : DVec3(0.0, 1.0, 0.0);
    const DVec3 u = glm::normalize(glm::cross(helper, w));
    const DVec3 v = glm::cross(w, u);  // u x v = w: counter-clockwise seen from w
    proj.points.reserve(n);
    for (const Vec3& p : polygon) {
        const DVec3 d = DVec3(p) - centre;
        proj.points.emplace_back(glm::dot(d, u), glm::dot(d, v));
    }
    proj.coordError = maxAbs * std::ldexp(1.0, -23);
    return proj;
}

// Convex up to the rounding of the float input (a big circle's vertices are too close
// for exact convexity), and winding once around (a pentagram turns left everywhere too).
bool nearlyConvex(const Projection& proj) {
    const std::vector<P2>& q = proj.points;
    const size_t n = q.size();
    double turning = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const P2 e1 = q[i] - q[(i + n - 1) % n];
        const P2 e2 = q[(i + 1) % n] - q[i];
        const double cross = e1.x * e2.y - e1.y * e2.x;
        const double tolerance = 8.0 * proj.coordError * (glm::length(e1) + glm::length(e2));
        if (cross < -tolerance) return false;
        turning += std::atan2(cross, glm::dot(e1, e2));
    }
    return std::fabs(turning - 2.0 * double(kPi)) < 1.0;
}

// Ear clipping over a doubly linked ring (Eberly, "Triangulation by Ear Clipping",
// 2002): an ear is a convex vertex whose triangle holds no reflex vertex, and only
// reflex vertices need testing. A clip changes the angles at its two neighbours only,
// so those are re-examined and queued (stale queue entries are skipped by a stamp).
// Taking the queue in order clips every other vertex of a round: a zigzag of
// well-shaped triangles rather than a fan of slivers.
class EarClipper {
public:
    // convex: the caller proved the polygon convex; every vertex is then an ear.
    EarClipper(std::vector<P2> points, bool convex)
        : q_(std::move(points)), n_(uint32_t(q_.size())), convex_(convex), prev_(n_), next_(n_),
          stamp_(n_, 0), removed_(n_, 0), reflex_(n_, 0), isBlocker_(n_, 0) {
        for (uint32_t i = 0; i < n_; ++i) {
            prev_[i] = (i + n_ - 1) % n_;
            next_[i] = (i + 1) % n_;
        }
        for (uint32_t i = 0; i < n_; ++i) updateReflex(i);
    }

    bool run(std::vector<std::array<uint32_t, 3>>& out) {
        for (uint32_t i = 0; i < n_; ++i)
            if (isEar(i)) queue_.push_back({i, 0});
        uint32_t remaining = n_;
        uint32_t anyLive = 0;
        while (remaining > 3) {
            if (work_ > kWorkLimit) return false;
            // An ear far from the last clips, freed by a blocker turning convex, is not
            // queued: when the queue runs dry look everywhere once; no ear at all means a
            // tangled polygon, where the flattest vertex goes.
            uint32_t ear;
            if (!popEar(ear) && !(rescan(anyLive) && popEar(ear))) ear = flattestVertex(anyLive);
            const uint32_t a = prev_[ear], c = next_[ear];
            out.push_back({a, ear, c});
            removed_[ear] = 1;
            next_[a] = c;
            prev_[c] = a;
            --remaining;
            anyLive = a;
            updateReflex(a);
            updateReflex(c);
            requeue(a);
            requeue(c);
        }
        out.push_back({prev_[anyLive], anyLive, next_[anyLive]});
        return true;
    }

private:
    struct Entry {
        uint32_t vertex;
        uint32_t stamp;
    };

    double turn(uint32_t i) const { return area2(q_[prev_[i]], q_[i], q_[next_[i]]); }

    void updateReflex(uint32_t i) {
        reflex_[i] = !(turn(i) > 0.0);
        if (reflex_[i] && !isBlocker_[i]) {
            isBlocker_[i] = 1;
            blockers_.push_back(i);
        }
    }

    bool isEar(uint32_t i) {
        ++work_;
        if (convex_) return true;
        if (reflex_[i]) return false;
        const uint32_t a = prev_[i], c = next_[i];
        const P2 &pa = q_[a], &pb = q_[i], &pc = q_[c];
        for (const uint32_t r : blockers_) {
            ++work_;
            if (removed_[r] || !reflex_[r] || r == a || r == i || r == c) continue;
            const P2& p = q_[r];
            // A repeated vertex (a hole joined by a bridge) touches the ear, not inside it.
            if (p == pa || p == pb || p == pc) continue;
            if (area2(pa, pb, p) >= 0.0 && area2(pb, pc, p) >= 0.0 && area2(pc, pa, p) >= 0.0)
                return false;
        }
        return true;
    }

    void requeue(uint32_t i) {
        ++stamp_[i];
        if (isEar(i)) queue_.push_back({i, stamp_[i]});
    }

    bool popEar(uint32_t& ear) {
        while (head_ < queue_.size()) {
            const Entry e = queue_[head_++];
            if (!removed_[e.vertex] && e.stamp == stamp_[e.vertex]) {
                ear = e.vertex;
                return true;
            }
        }
        return false;
    }

    bool rescan(uint32_t start) {
        queue_.clear();
        head_ = 0;
        uint32_t i = start;
        do {
            ++stamp_[i];
            if (isEar(i)) queue_.push_back({i, stamp_[i]});
            i = next_[i];
        } while (i != start);
        return !queue_.empty();
    }

    // The vertex whose clipping adds the least area: a collinear one if any.
    uint32_t flattestVertex(uint32_t start) {
        uint32_t best = start;
        double bestArea = std::fabs(turn(start));
        for (uint32_t i = next_[start]; i != start; i = next_[i]) {
            ++work_;
            const double a = std::fabs(turn(i));
            if (a < bestArea) {
                bestArea = a;
                best = i;
            }
        }
        return best;
    }

    std::vector<P2> q_;
    uint32_t n_;
    bool convex_;
    std::vector<uint32_t> prev_, next_, stamp_;
    std::vector<uint8_t> removed_, reflex_, isBlocker_;
    std::vector<uint32_t> blockers_;  // every vertex ever reflex; re-checked when used
    std::vector<Entry> queue_;
    size_t head_ = 0;
    uint64_t work_ = 0;
};

}  // namespace

bool triangulatePolygon(const std::vector<Vec3>& polygon, std::vector<std::array<uint32_t, 3>>& out) {
    const size_t n = polygon.size();
    if (n < 3) return true;
    if (n == 3) {
        out.push_back({0, 1, 2});
        return true;
    }
    Projection proj = project(polygon);
    if (!proj.hasPlane) {
        // Without a plane there is no inside to respect: the fan's triangles are all
        // degenerate for collinear vertices, and ear clipping would find no ears.
        for (uint32_t i = 1; i + 1 < n; ++i) out.push_back({0, i, i + 1});
        return true;
    }
    const bool convex = n > kMaxEarClipVertices;
    if (convex && !nearlyConvex(proj)) return false;
    const size_t before = out.size();
    if (EarClipper(std::move(proj.points), convex).run(out)) return true;
    out.resize(before);
    return false;
}

}  // namespace rt
