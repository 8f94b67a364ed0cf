// Image comparisons for bench/smallvcm.sh (ours side by side with SmallVCM's path tracer) and
// bench/cycles/agree.sh (with Blender Cycles):
//
//   build/bench/smallvcm_compare agree OTHER OURS_A OURS_B [--block N] [--ratio R | --other-b OTHER_B]
//   build/bench/smallvcm_compare rmse IMAGE REF_A REF_B
//
// Images: PFM or flat Radiance .hdr (bench/image_read.h), all the same size.
//
// agree: does OTHER (another renderer's image) have the expectation of ours? OURS_A and
// OURS_B are two independent renders of ours with R times OTHER's samples per pixel
// (default 1). Per pixel and channel the variance of one of them is estimated as
// v = (a - b)^2 / 2, and OTHER's is taken to be R v (an estimator with the same
// sampling: `rmse` at equal samples checks it), so OTHER - (a + b) / 2 has variance
// (R + 1/2) v. With --other-b (bench/cycles/agree.sh: Cycles, whose noise is not ours),
// OTHER is the mean of two independent images of its own, OTHER and OTHER_B, whose
// variance is estimated from their difference as ours is: (o - o_b)^2 / 4 + (a - b)^2 / 4.
// Prints the image
// mean of each channel with its z-score, and over the N x N blocks (default 16) the
// z-scores of the block means: mean z^2 (1 when the images agree and the noise model
// holds), the median |z| (0.674 expected; unlike mean z^2 it ignores a few fireflies of
// heavy-tailed paths), the share of |z| > 3 (0.0027 expected) and the largest |z| with its block.
//
// rmse: the RMSE of IMAGE against the reference (REF_A + REF_B) / 2 of two independent
// halves, the reference's own variance subtracted (bench/converge_metrics.h), and the
// signed bias (mean of IMAGE - reference). Exit status 2 on bad usage or input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/converge_metrics.h"
#include "bench/image_read.h"

namespace rt::bench {
namespace {

void checkSameSize(const FloatImage& a, const FloatImage& b, const std::string& nameB) {
    if (a.width != b.width || a.height != b.height)
        throw std::runtime_error(nameB + ": " + std::to_string(b.width) + "x" + std::to_string(b.height) +
                                 ", the first image is " + std::to_string(a.width) + "x" + std::to_string(a.height));
}

struct Sums {
    double difference = 0.0, variance = 0.0;
    double z() const { return variance > 0.0 ? difference / std::sqrt(variance) : 0.0; }
};

int agree(const std::string& otherPath, const std::string& otherBPath, const std::string& aPath,
          const std::string& bPath, int block, double ratio) {
    const FloatImage a = readFloatImage(aPath), b = readFloatImage(bPath);
    FloatImage other = readFloatImage(otherPath), otherB;
    checkSameSize(other, a, aPath);
    checkSameSize(other, b, bPath);
    if (!otherBPath.empty()) {
        otherB = readFloatImage(otherBPath);
        checkSameSize(other, otherB, otherBPath);
    }
    const int w = other.width, h = other.height;
    const int bx = (w + block - 1) / block, by = (h + block - 1) / block;
    std::vector<Sums> blocks(size_t(bx) * by * 3);
    Sums global[3];
    double meanOther[3] = {0, 0, 0}, meanOurs[3] = {0, 0, 0};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                const size_t i = (size_t(y) * w + x) * 3 + c;
                const double ours = 0.5 * (double(a.rgb[i]) + b.rgb[i]);
                const double oursSpread = double(a.rgb[i]) - b.rgb[i];
                double theirs = other.rgb[i], v = (ratio + 0.5) * 0.5 * oursSpread * oursSpread;
                if (!otherBPath.empty()) {
                    const double theirSpread = double(other.rgb[i]) - otherB.rgb[i];
                    theirs = 0.5 * (double(other.rgb[i]) + otherB.rgb[i]);
                    v = 0.25 * (theirSpread * theirSpread + oursSpread * oursSpread);
                }
                const double d = theirs - ours;
                Sums& s = blocks[(size_t(y / block) * bx + x / block) * 3 + c];
                s.difference += d;
                s.variance += v;
                global[c].difference += d;
                global[c].variance += v;
                meanOther[c] += theirs;
                meanOurs[c] += ours;
            }
    const double pixels = double(w) * h;
    for (int c = 0; c < 3; ++c)
        std::printf("mean %c other %.6g ours %.6g ratio %.5f z %.2f\n", "rgb"[c], meanOther[c] / pixels,
                    meanOurs[c] / pixels, meanOurs[c] > 0.0 ? meanOther[c] / meanOurs[c] : 0.0, global[c].z());
    double sumZ2 = 0.0, maxZ = 0.0;
    size_t counted = 0, over3 = 0, worst = 0;
    std::vector<double> absZ;
    for (size_t k = 0; k < blocks.size(); ++k) {
        if (!(blocks[k].variance > 0.0)) continue;  // black in both: nothing to test
        const double z = blocks[k].z();
        sumZ2 += z * z;
        absZ.push_back(std::fabs(z));
        ++counted;
        if (std::fabs(z) > 3.0) ++over3;
        if (std::fabs(z) > std::fabs(maxZ)) maxZ = z, worst = k;
    }
    const size_t cell = worst / 3;
    std::nth_element(absZ.begin(), absZ.begin() + absZ.size() / 2, absZ.end());
    const double medianZ = absZ.empty() ? 0.0 : absZ[absZ.size() / 2];
    std::printf("blocks %dx%d tested %zu mean_z2 %.3f median_abs_z %.3f over3 %.4f max_z %.2f at %zu,%zu %c\n", block,
                block, counted, counted ? sumZ2 / counted : 0.0, medianZ, counted ? double(over3) / counted : 0.0, maxZ,
                (cell % bx) * block, (cell / bx) * block, "rgb"[worst % 3]);
    return 0;
}

int rmse(const std::string& imagePath, const std::string& aPath, const std::string& bPath) {
    const FloatImage image = readFloatImage(imagePath), a = readFloatImage(aPath), b = readFloatImage(bPath);
    checkSameSize(image, a, aPath);
    checkSameSize(image, b, bPath);
    std::vector<float> reference(a.rgb.size());
    for (size_t i = 0; i < reference.size(); ++i) reference[i] = 0.5f * (a.rgb[i] + b.rgb[i]);
    const ImageErrors e = imageErrors(image.rgb, reference, referenceVariance(a.rgb, b.rgb));
    std::printf("rmse %.6g bias %.6g\n", e.rmse, e.bias);
    return 0;
}

int usage() {
    std::fprintf(stderr,
                 "usage: smallvcm_compare agree OTHER OURS_A OURS_B [--block N] [--ratio R | --other-b OTHER_B]\n"
                 "       smallvcm_compare rmse IMAGE REF_A REF_B\n"
                 "(images: .pfm or flat Radiance .hdr of one size)\n");
    return 2;
}

int run(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() == 4 && args[0] == "rmse") return rmse(args[1], args[2], args[3]);
    if (args.size() >= 4 && args[0] == "agree") {
        int block = 16;
        double ratio = 1.0;
        std::string otherB;
        for (size_t i = 4; i < args.size(); i += 2) {
            if (i + 1 >= args.size()) return usage();
            if (args[i] == "--block") {
                block = std::atoi(args[i + 1].c_str());
                if (block <= 0) throw std::runtime_error("--block " + args[i + 1] + ": want a positive number of pixels");
            } else if (args[i] == "--ratio") {
                ratio = std::atof(args[i + 1].c_str());
                if (!(ratio > 0.0)) throw std::runtime_error("--ratio " + args[i + 1] + ": want a positive number");
            } else if (args[i] == "--other-b") {
                otherB = args[i + 1];
            } else {
                return usage();
            }
        }
        return agree(args[1], otherB, args[2], args[3], block, ratio);
    }
    return usage();
}

}  // namespace
}  // namespace rt::bench

int main(int argc, char** argv) {
    try {
        return rt::bench::run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "smallvcm_compare: %s\n", e.what());
        return 2;
    }
}
