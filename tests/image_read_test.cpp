// bench/image_read.h: our PFMs read back bit for bit in top-row-first order, Radiance
// RGBE decoded with the half-unit offset, and bad files refused with their name.
#include <doctest/doctest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "bench/image_read.h"
#include "platform/image.h"
#include "scratch_dir.h"

namespace rt::test {
namespace {

TEST_CASE("image_read: a PFM of ours comes back bit for bit, top row first") {
    ScratchDir dir;
    const std::vector<float> image = {1.5f, -0.0f, 2.0f, 0.25f, 3e38f, 1e-30f,  // top row
                                      7.0f, 0.1f, 0.0f, 4.0f, 5.0f, 6.0f};     // bottom row
    const std::string path = dir.file("x.pfm");
    REQUIRE(platform::writePfm(path, 2, 2, image.data()) == "");
    const bench::FloatImage back = bench::readFloatImage(path);
    CHECK(back.width == 2);
    CHECK(back.height == 2);
    CHECK(back.rgb == image);
}

TEST_CASE("image_read: flat RGBE, '-Y H +X W', decoded as (m + 0.5) 2^(e - 136)") {
    ScratchDir dir;
    std::string file = "#?RADIANCE\n# a comment\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 1\n";
    file += std::string("\x80\x40\x00\x81", 4);  // top: (128.5, 64.5, 0) 2^-7
    file += std::string("\x00\x00\x00\x00", 4);  // bottom: black
    const bench::FloatImage im = bench::readFloatImage(dir.write("x.hdr", file));
    REQUIRE(im.width == 1);
    REQUIRE(im.height == 2);
    CHECK(im.rgb[0] == 128.5f / 128.0f);
    CHECK(im.rgb[1] == 64.5f / 128.0f);
    CHECK(im.rgb[2] == 0.0f);
    for (int c = 3; c < 6; ++c) CHECK(im.rgb[c] == 0.0f);
}

TEST_CASE("image_read: refuses what it cannot read, naming the file") {
    ScratchDir dir;
    const auto refused = [&](const std::string& name, const std::string& bytes, const std::string& what) {
        CAPTURE(name);
        const std::string path = dir.write(name, bytes);
        try {
            bench::readFloatImage(path);
            FAIL("read " << path);
        } catch (const std::runtime_error& e) {
            const std::string message = e.what();
            CHECK(message.find(path) == 0);
            CHECK(message.find(what) != std::string::npos);
        }
    };
    refused("gray.pfm", "Pf\n1 1\n-1\n" + std::string(4, '\0'), "neither");
    refused("short.pfm", "PF\n2 2\n-1\n" + std::string(12, '\0'), "shorter");
    refused("big.pfm", "PF\n1 1\n1\n" + std::string(12, '\0'), "big-endian");
    refused("flipped.hdr", "#?RADIANCE\n\n+Y 1 +X 1\n" + std::string(4, '\0'), "orientation");
    refused("rle.hdr", "#?RADIANCE\n\n-Y 1 +X 1\n" + std::string(3, '\0'), "not flat");
    refused("other.bmp", "BM", "neither");
}

}  // namespace
}  // namespace rt::test
