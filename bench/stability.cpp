// Numerical stability on stiff and extreme scenes (issue 6): one line per case with its
// expected answer (analytic, an independent reference in double, or an exact twin
// rendered in the same run with the same seed), the measured one, the relative error, the
// 5-sigma tolerance, NaN/Inf (dropped), saturated and length-capped sample counts, and time.
// See bench/stability_cases.h for the cases and bench/README.md for a measured table.
//   build/bench/stability [EFFORT]     EFFORT scales every case's samples (default 1)
// Exit status 1 if any case is outside its tolerance.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench/stability_cases.h"
#include "platform/threads.h"

using namespace rt;
using namespace rt::stability;

namespace {

void printHeader() {
    std::printf("| case | expected from | expected | measured | rel. error | 5 sigma (rel.) | worst region diff/tol "
                "| NaN/Inf | saturated | capped | s | |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void printRow(const Row& r) {
    const double tol = r.cmp.expected != 0.0 ? 5.0 * r.cmp.standardError / std::fabs(r.cmp.expected) : 0.0;
    char worst[32] = "-";
    if (!r.saturationExpected && r.cmp.worstWhere != "-") std::snprintf(worst, sizeof worst, "%.2f", r.cmp.worst);
    std::printf("| %s | %s | %.6g | %.6g | %+.2e | %.1e | %s | %llu | %llu | %llu | %.1f | %s |\n", r.name.c_str(),
                r.reference.c_str(), r.cmp.expected, r.cmp.measured, r.cmp.relativeError(), tol, worst,
                (unsigned long long)r.dropped, (unsigned long long)r.saturated, (unsigned long long)r.capped, r.seconds,
                r.pass() ? (r.saturationExpected ? "ok (reported)" : "ok") : "FAIL");
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    const double effort = argc > 1 ? std::atof(argv[1]) : 1.0;
    auto spp = [effort](int n) { return std::max(1, int(n * effort + 0.5)); };
    platform::setThreadCount(platform::hardwareThreads());
    std::printf("stability: %d threads, effort %g\n\n", platform::threadCount(), effort);
    printHeader();

    std::vector<Row> rows;
    std::vector<std::string> notes;
    auto add = [&](const Row& r) {
        printRow(r);
        rows.push_back(r);
        if (!r.note.empty()) notes.push_back(r.name + ": " + r.note);
        if (!r.pass()) notes.push_back(r.name + ": FAIL at " + r.cmp.worstWhere);
    };

    // Stiff cases: reflectance up to 0.999, the length cap, Phong exponents up to 1e5.
    for (float rho : {0.5f, 0.9f, 0.99f, 0.999f}) {
        const int size = rho < 0.995f ? 16 : 8, base = rho < 0.95f ? 256 : 48;
        add(furnaceCase(true, rho, size, spp(base)));
        add(furnaceCase(false, rho, size, spp(base)));
    }
    add(furnaceCapCase(0.999f, 4, 1));
    add(furnaceMinDepthCase(0.999f, 7000, 8, spp(16)));
    add(glossyFurnaceCase(0.45f, 0.45f, 1e3f, 16, spp(128), 200000));
    for (float n : {1e3f, 1e4f, 1e5f}) add(glossyFurnaceCase(0.0f, 0.9f, n, 16, spp(128), 200000));
    add(glossyFurnaceCase(0.0f, 0.99f, 1e5f, 16, spp(32), 20000));
    for (float n : {1e3f, 1e4f, 1e5f}) add(phongAlbedoCase(n, 16, spp(1024)));
    add(mirrorBoxCase(true, 32, spp(64)));
    add(mirrorBoxCase(false, 16, spp(4)));
    add(glassCase(8, 1));

    // Extreme scales and places, a tiny light.
    const int size = 48, cornellSpp = spp(32);
    for (const char* name : {"cornell-area-spheres", "cornell"}) {
        RenderSpec twinSpec;
        twinSpec.spp = cornellSpp;
        const Image twin = renderImage(builtinScene(name, size), twinSpec);
        for (double scale : {1e-4, 1e-2, 1e2, 1e4}) add(scaledCornellCase(name, scale, twin, size, cornellSpp));
    }
    add(translatedCornellCase("cornell-area-spheres", 1e4, size, spp(16)));
    add(translatedCornellCase("cornell-area-spheres", 1e5, size, spp(64)));
    for (const char* name : {"cornell-area-diffuse", "cornell"}) add(translatedCornellCase(name, 1e5, size, spp(64)));
    add(tinyLightCase(size, spp(64)));

    // Degenerate geometry and grazing rays.
    for (FaceMesh mesh : {FaceMesh::Strips, FaceMesh::Fan, FaceMesh::Coplanar, FaceMesh::Degenerate})
        add(degenerateCase(mesh, 16, spp(64)));
    for (float z : {0.0f, 0.37f}) {
        add(grazingPlaneCase(z, 20.0f, 32, spp(32)));
        add(grazingPlaneCase(z, 0.01f, 32, spp(32)));
    }
    add(grazingPlaneCase(0.0f, 0.01f, 32, spp(32), true));
    add(radianceScaleCase(1e-9f, 8, spp(64)));
    add(radianceScaleCase(1e9f, 8, 64));
    add(nanRayCase(200000, 20000));
    add(builtinScenesCase(24, spp(4)));

    int failed = 0;
    double seconds = 0.0;
    for (const Row& r : rows) {
        failed += !r.pass();
        seconds += r.seconds;
    }
    std::printf("\n");
    for (const std::string& n : notes) std::printf("- %s\n", n.c_str());
    std::printf("\n%zu cases, %d outside tolerance, %.0f s\n", rows.size(), failed, seconds);
    return failed ? 1 : 0;
}
