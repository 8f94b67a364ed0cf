// Tests for platform/: threads, image files, CPU and memory info, stop signals.
#include <doctest/doctest.h>

#include "platform/cpu.h"
#include "platform/image.h"
#include "platform/memory.h"
#include "platform/signals.h"
#include "platform/threads.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <thread>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#endif

// Decodes our PNGs so the test compares pixels, not just headers.
#define STBI_NO_STDIO
#include <stb/stb_image.h>  // compiled in scene/stb_image.cpp

namespace fs = std::filesystem;

namespace {

// --- threads -----------------------------------------------------------------

#if defined(RT_THREADS_SERIAL)
constexpr bool kSerial = true;
#else
constexpr bool kSerial = false;
#endif

int expectedWorkers(int requested) { return kSerial ? 1 : requested; }

// Restores the default thread count however a test case ends.
struct ThreadCountScope {
    explicit ThreadCountScope(int n) { platform::setThreadCount(n); }
    ~ThreadCountScope() { platform::setThreadCount(0); }
};

TEST_CASE("parallelFor visits every index exactly once, worker ids in range") {
    for (int threads : {1, 2, 5}) {
        ThreadCountScope scope(threads);
        REQUIRE(platform::threadCount() == expectedWorkers(threads));
        for (int count : {0, 1, 7, 1000}) {
            CAPTURE(threads);
            CAPTURE(count);
            std::vector<std::atomic<int>> visits(static_cast<size_t>(count));
            std::atomic<int> badIndex{0}, badWorker{0};
            platform::parallelFor(count, [&](int index, int worker) {
                if (index < 0 || index >= count) {
                    ++badIndex;
                    return;
                }
                ++visits[static_cast<size_t>(index)];
                if (worker < 0 || worker >= platform::threadCount()) ++badWorker;
            });
            CHECK(badIndex == 0);
            CHECK(badWorker == 0);
            int wrong = 0;
            for (const std::atomic<int>& v : visits) wrong += v != 1;
            CHECK(wrong == 0);
        }
    }
}

TEST_CASE("parallelFor never runs two bodies on one worker at once, and claims in order") {
    ThreadCountScope scope(5);
    const int workers = platform::threadCount();
    std::vector<std::atomic<int>> busy(static_cast<size_t>(workers));
    std::vector<std::atomic<int>> lastIndex(static_cast<size_t>(workers));
    for (std::atomic<int>& last : lastIndex) last = -1;
    std::atomic<int> clashes{0}, outOfOrder{0};
    platform::parallelFor(300, [&](int index, int worker) {
        const size_t w = static_cast<size_t>(worker);
        if (busy[w].exchange(1) != 0) ++clashes;
        if (lastIndex[w].exchange(index) >= index) ++outOfOrder;  // each worker's claims increase
        std::this_thread::sleep_for(std::chrono::microseconds(20));
        busy[w] = 0;
    });
    CHECK(clashes == 0);
    CHECK(outOfOrder == 0);
}

TEST_CASE("parallelFor with one thread runs in index order on the caller") {
    ThreadCountScope scope(1);
    const std::thread::id caller = std::this_thread::get_id();
    std::vector<int> order;
    bool otherThread = false;
    platform::parallelFor(50, [&](int index, int worker) {
        order.push_back(index * 10 + worker);
        otherThread = otherThread || std::this_thread::get_id() != caller;
    });
    std::vector<int> expected;
    for (int i = 0; i < 50; ++i) expected.push_back(i * 10);
    CHECK(order == expected);
    CHECK_FALSE(otherThread);
}

TEST_CASE("parallelFor with several threads really runs bodies at the same time") {
    if (kSerial) return;
    ThreadCountScope scope(2);
    // Both bodies wait for each other; a backend that ran them one after the other
    // would time out here instead of meeting.
    std::atomic<int> arrived{0};
    std::atomic<int> met{0};
    platform::parallelFor(2, [&](int, int) {
        ++arrived;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (arrived < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
        if (arrived == 2) ++met;
    });
    CHECK(met == 2);
}

TEST_CASE("nested parallelFor runs inline on the outer worker") {
    ThreadCountScope scope(3);
    std::atomic<int> mismatches{0}, innerVisits{0};
    platform::parallelFor(6, [&](int, int outer) {
        platform::parallelFor(4, [&](int, int inner) {
            if (inner != outer) ++mismatches;
            ++innerVisits;
        });
    });
    CHECK(mismatches == 0);
    CHECK(innerVisits == 24);
    // The caller is no longer inside a body: a later call may spread again.
    std::atomic<int> visits{0};
    platform::parallelFor(10, [&](int, int) { ++visits; });
    CHECK(visits == 10);
}

TEST_CASE("thread count defaults to the hardware and names its backend") {
    CHECK(platform::hardwareThreads() >= 1);
    platform::setThreadCount(0);
    CHECK(platform::threadCount() == (kSerial ? 1 : platform::hardwareThreads()));
    platform::setThreadCount(-3);
    CHECK(platform::threadCount() == (kSerial ? 1 : platform::hardwareThreads()));
    const std::string name = platform::threadBackendName();
#if defined(RT_THREADS_OPENMP)
    CHECK(name == "openmp");
#elif defined(RT_THREADS_STD)
    CHECK(name == "std::thread");
#else
    CHECK(name == "serial");
#endif
}

// --- image files ---------------------------------------------------------------

// A fresh directory under the system temp directory, removed with everything in it.
struct TempDir {
    fs::path path;
    TempDir() {
        const auto tick = std::chrono::steady_clock::now().time_since_epoch().count();
        for (int n = 0;; ++n) {  // another test process may have taken the name
            path = fs::temp_directory_path() / ("platform_test-" + std::to_string(tick) + "-" + std::to_string(n));
            if (fs::create_directory(path)) break;
        }
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

std::set<std::string> listDir(const fs::path& dir) {
    std::set<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<unsigned char> bytesOf(const std::string& s) { return std::vector<unsigned char>(s.begin(), s.end()); }

const float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

// 3x2, top row first, covering black, mid grey, white, clamping and non-finite values.
const std::vector<float> kImage = {
    0.0f,  0.5f,   1.0f,  2.0f,  -1.0f, kNaN, kInf, -kInf, 0.0031308f,  // top row
    0.001f, 0.2f, 0.8f, 1e30f, 0.5f,  0.0f, 0.0f, 0.0f,  0.0f,        // bottom row
};
// round(255 * srgb(v)) worked out by hand from the IEC 61966-2-1 curve; 0 for non-finite.
const std::vector<unsigned char> kImageBytes = {
    0, 188, 255, 255, 0, 0, 0, 0, 10,  //
    3, 124, 231, 255, 188, 0, 0, 0, 0,
};

TEST_CASE("PPM: exact header and 8-bit sRGB bytes, top row first") {
    TempDir dir;
    const std::string path = dir / "x.ppm";
    REQUIRE(platform::writePpm(path, 3, 2, kImage.data()) == "");
    const std::string file = readFile(path);
    const std::string header = "P6\n3 2\n255\n";
    REQUIRE(file.size() == header.size() + kImageBytes.size());
    CHECK(file.substr(0, header.size()) == header);
    CHECK(bytesOf(file.substr(header.size())) == kImageBytes);
    CHECK(listDir(dir.path) == std::set<std::string>{"x.ppm"});
}

TEST_CASE("PPM: exposure scales linear radiance before encoding") {
    TempDir dir;
    const float quarter[3] = {0.25f, 0.25f, 0.0f};
    REQUIRE(platform::writeImage(dir / "x.PPM", 1, 1, quarter, 2.0f) == "");
    CHECK(bytesOf(readFile(dir / "x.PPM").substr(11)) == std::vector<unsigned char>{188, 188, 0});
}

TEST_CASE("PPM: writing again replaces the file by rename, never in place") {
    TempDir dir;
    const std::string path = dir / "x.ppm";
    const float black[3] = {0.0f, 0.0f, 0.0f};
    const float white[3] = {1.0f, 1.0f, 1.0f};
    REQUIRE(platform::writePpm(path, 1, 1, black) == "");
    // A second name for the old file: an in-place rewrite would change it too.
    fs::create_hard_link(path, dir.path / "old.ppm");
    REQUIRE(platform::writePpm(path, 1, 1, white) == "");
    CHECK(readFile(path) == std::string("P6\n1 1\n255\n\xff\xff\xff"));
    CHECK(readFile(dir / "old.ppm") == std::string("P6\n1 1\n255\n\0\0\0", 14));
    CHECK(listDir(dir.path) == std::set<std::string>{"old.ppm", "x.ppm"});
}

uint32_t bitsOf(float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    return bits;
}

float floatFromBits(uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}

// Reads file float k as little-endian whatever this machine's byte order.
uint32_t littleEndianAt(const std::string& data, size_t k) {
    uint32_t bits = 0;
    for (size_t b = 0; b < 4; ++b) bits |= uint32_t(static_cast<unsigned char>(data[4 * k + b])) << (8 * b);
    return bits;
}

TEST_CASE("PFM: exact header, little endian, bottom row first, float bits kept") {
    TempDir dir;
    const float payloadNaN = floatFromBits(0x7fc12345u);
    const float denormal = floatFromBits(0x00000123u);
    const std::vector<float> image = {
        1.5f, -0.0f, kInf, payloadNaN, denormal, -kInf,   // top row
        0.25f, 3e38f, -2.0f, 1e-30f, 7.0f, 0.1f,          // bottom row
    };
    const std::string path = dir / "x.pfm";
    REQUIRE(platform::writePfm(path, 2, 2, image.data()) == "");
    const std::string file = readFile(path);
    const std::string header = "PF\n2 2\n-1.0\n";
    REQUIRE(file.size() == header.size() + image.size() * 4);
    CHECK(file.substr(0, header.size()) == header);
    const std::string data = file.substr(header.size());
    for (size_t fileRow = 0; fileRow < 2; ++fileRow) {
        const size_t imageRow = 1 - fileRow;
        for (size_t i = 0; i < 6; ++i) {
            CAPTURE(fileRow);
            CAPTURE(i);
            CHECK(littleEndianAt(data, fileRow * 6 + i) == bitsOf(image[imageRow * 6 + i]));
        }
    }
    // Exposure belongs to the 8-bit formats only.
    const std::string scaled = dir / "y.PFM";
    REQUIRE(platform::writeImage(scaled, 2, 2, image.data(), 4.0f) == "");
    CHECK(readFile(scaled) == file);
    CHECK(listDir(dir.path) == std::set<std::string>{"x.pfm", "y.PFM"});
}

uint32_t bigEndianAt(const std::string& s, size_t at) {
    uint32_t v = 0;
    for (size_t b = 0; b < 4; ++b) v = (v << 8) | static_cast<unsigned char>(s[at + b]);
    return v;
}

TEST_CASE("PNG: signature, IHDR size and the same pixels as the PPM") {
    TempDir dir;
    const std::string path = dir / "x.png";
    REQUIRE(platform::writeImage(path, 3, 2, kImage.data()) == "");
    const std::string file = readFile(path);
    REQUIRE(file.size() > 33);
    CHECK(file.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
    CHECK(bigEndianAt(file, 8) == 13);  // IHDR data length
    CHECK(file.substr(12, 4) == "IHDR");
    CHECK(bigEndianAt(file, 16) == 3);  // width
    CHECK(bigEndianAt(file, 20) == 2);  // height
    CHECK(static_cast<unsigned char>(file[24]) == 8);  // bits per channel
    CHECK(static_cast<unsigned char>(file[25]) == 2);  // colour type RGB

    int w = 0, h = 0, channels = 0;
    unsigned char* decoded = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(file.data()),
                                                   static_cast<int>(file.size()), &w, &h, &channels, 3);
    REQUIRE(decoded != nullptr);
    CHECK(std::vector<unsigned char>(decoded, decoded + 3 * 2 * 3) == kImageBytes);
    stbi_image_free(decoded);
    CHECK(listDir(dir.path) == std::set<std::string>{"x.png"});
}

TEST_CASE("band by band: the bytes of the whole image, black rows as zero rows") {
    TempDir dir;
    // 3x5: the 3x2 test image, a row of itself again, then two black rows.
    std::vector<float> image = kImage;
    image.insert(image.end(), kImage.begin(), kImage.begin() + 9);
    image.resize(3 * 5 * 3, 0.0f);
    for (const char* ext : {".png", ".ppm", ".pfm"}) {
        CAPTURE(ext);
        const std::string whole = dir / (std::string("whole") + ext), bands = dir / (std::string("bands") + ext);
        REQUIRE(platform::writeImage(whole, 3, 5, image.data(), 2.0f) == "");
        platform::ImageWriter out(bands, platform::imageFormatOf(bands), 3, 5, 2.0f);
        CHECK(out.writeRows(2, image.data()));
        CHECK(out.writeRows(1, image.data() + 2 * 9));
        CHECK_FALSE(out.finish());  // two rows short: refused, and nothing is left
        CHECK_FALSE(fs::exists(bands));
        platform::ImageWriter again(bands, platform::imageFormatOf(bands), 3, 5, 2.0f);
        CHECK(again.writeRows(3, image.data()));
        CHECK(again.writeBlackRows(2));
        CHECK_FALSE(again.writeBlackRows(1));  // past the last row
        platform::ImageWriter third(bands, platform::imageFormatOf(bands), 3, 5, 2.0f);
        CHECK(third.writeRows(3, image.data()));
        CHECK(third.writeBlackRows(2));
        CHECK(third.finish());
        CHECK(readFile(bands) == readFile(whole));
    }
    CHECK(listDir(dir.path) == std::set<std::string>{"whole.png", "whole.ppm", "whole.pfm", "bands.png", "bands.ppm",
                                                     "bands.pfm"});
}

TEST_CASE("failed writes return a message naming the path and leave no file") {
    TempDir dir;
    const float pixel[3] = {0.5f, 0.5f, 0.5f};
    auto expectFailure = [&](const std::string& path, const std::string& error) {
        CAPTURE(path);
        CAPTURE(error);
        CHECK(error.rfind("cannot write " + path + ": ", 0) == 0);
        CHECK(error.find('\n') == std::string::npos);
    };

    SUBCASE("directory does not exist") {
        const std::string path = dir / "missing/x.png";
        expectFailure(path, platform::writeImage(path, 1, 1, pixel));
        CHECK_FALSE(fs::exists(dir.path / "missing"));
        CHECK(platform::checkWritable(path) != "");
    }
    SUBCASE("a file where the directory should be") {
        std::ofstream(dir / "plain") << "x";
        const std::string path = dir / "plain/x.ppm";
        expectFailure(path, platform::writeImage(path, 1, 1, pixel));
        expectFailure(path, platform::checkWritable(path));
    }
    SUBCASE("the path is a directory") {
        fs::create_directory(dir.path / "sub.pfm");
        const std::string path = dir / "sub.pfm";
        expectFailure(path, platform::writeImage(path, 1, 1, pixel));
        expectFailure(path, platform::checkWritable(path));
        CHECK(fs::is_directory(path));
        CHECK(fs::is_empty(path));
    }
#if defined(__unix__) || defined(__APPLE__)
    SUBCASE("a pipe at the path is not replaced") {
        const std::string path = dir / "pipe.ppm";
        REQUIRE(mkfifo(path.c_str(), 0600) == 0);
        expectFailure(path, platform::writePpm(path, 1, 1, pixel));
        expectFailure(path, platform::checkWritable(path));
        CHECK(fs::is_fifo(path));
    }
    SUBCASE("the disk fills up half way through (a file size limit stands in)") {
        // The limit makes write() fail with EFBIG instead of raising SIGXFSZ.
        const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
        rlimit oldLimit{};
        REQUIRE(getrlimit(RLIMIT_FSIZE, &oldLimit) == 0);
        rlimit small = oldLimit;
        small.rlim_cur = 16;
        REQUIRE(setrlimit(RLIMIT_FSIZE, &small) == 0);
        const std::vector<float> big(64 * 64 * 3, 0.5f);
        const std::string path = dir / "x.ppm";
        const std::string error = platform::writePpm(path, 64, 64, big.data());
        setrlimit(RLIMIT_FSIZE, &oldLimit);
        std::signal(SIGXFSZ, oldHandler);
        expectFailure(path, error);
        CHECK(fs::is_empty(dir.path));
    }
#endif
#if defined(__linux__)
    SUBCASE("a file system that takes no new files, whoever we are") {
        const std::string path = "/proc/platform_test.png";
        expectFailure(path, platform::writeImage(path, 1, 1, pixel));
        expectFailure(path, platform::checkWritable(path));
        CHECK_FALSE(fs::exists(path));
    }
#endif
    SUBCASE("unknown extension") {
        const std::string path = dir / "x.jpg";
        expectFailure(path, platform::writeImage(path, 1, 1, pixel));
    }
    SUBCASE("bad size, pixels or exposure") {
        expectFailure(dir / "x.png", platform::writePng(dir / "x.png", 0, 1, pixel));
        expectFailure(dir / "x.ppm", platform::writePpm(dir / "x.ppm", 1, -2, pixel));
        expectFailure(dir / "x.pfm", platform::writePfm(dir / "x.pfm", 1, 1, nullptr));
        expectFailure(dir / "x.png", platform::writePng(dir / "x.png", 1, 1, pixel, kNaN));
        expectFailure(dir / "x.ppm", platform::writePpm(dir / "x.ppm", 1, 1, pixel, -1.0f));
    }
    SUBCASE("a directory we may not write to") {
        const fs::path locked = dir.path / "locked";
        fs::create_directory(locked);
        fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
        // Root (and some file systems) ignore the permission bits: nothing to test then.
        const bool bypassed = static_cast<bool>(std::ofstream(locked / "probe"));
        if (bypassed) {
            MESSAGE("permission bits are not enforced for this user; skipping the locked-directory case");
            fs::remove(locked / "probe");
        } else {
            const std::string path = (locked / "x.png").string();
            expectFailure(path, platform::writeImage(path, 1, 1, pixel));
            expectFailure(path, platform::checkWritable(path));
            CHECK(fs::is_empty(locked));
        }
        fs::permissions(locked, fs::perms::owner_all);
        CHECK(listDir(dir.path) == std::set<std::string>{"locked"});
    }
    // Everything above leaves only what the case itself created.
    for (const std::string& name : listDir(dir.path)) CHECK(name.find(".tmp-") == std::string::npos);
    CHECK_FALSE(fs::exists(dir.path / "x.png"));
    CHECK_FALSE(fs::exists(dir.path / "x.ppm"));
    CHECK_FALSE(fs::exists(dir.path / "x.pfm"));
    CHECK_FALSE(fs::exists(dir.path / "x.jpg"));
}

TEST_CASE("checkWritable accepts a writable place and leaves nothing behind") {
    TempDir dir;
    CHECK(platform::checkWritable(dir / "x.png") == "");
    CHECK(fs::is_empty(dir.path));
    CHECK(platform::checkWritable("") != "");
}

TEST_CASE("supported image extensions") {
    CHECK(platform::isSupportedImageExtension("out/a.png"));
    CHECK(platform::isSupportedImageExtension("A.PNG"));
    CHECK(platform::isSupportedImageExtension("b.Ppm"));
    CHECK(platform::isSupportedImageExtension("dir.x/c.pfm"));
    CHECK_FALSE(platform::isSupportedImageExtension("a.jpg"));
    CHECK_FALSE(platform::isSupportedImageExtension("png"));
    CHECK_FALSE(platform::isSupportedImageExtension("a.png.bak"));
    CHECK_FALSE(platform::isSupportedImageExtension("a.png/b"));
    CHECK_FALSE(platform::isSupportedImageExtension(""));
}

double srgbReference(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055; }

TEST_CASE("linearToSrgb follows IEC 61966-2-1, clamps and is monotonic") {
    for (float x : {0.0f, 1e-4f, 0.0031308f, 0.01f, 0.18f, 0.5f, 0.9f, 1.0f}) {
        CAPTURE(x);
        CHECK(platform::linearToSrgb(x) == doctest::Approx(srgbReference(x)).epsilon(2e-6));
    }
    CHECK(platform::linearToSrgb(0.5f) == doctest::Approx(0.735357).epsilon(1e-6));
    CHECK(platform::linearToSrgb(-1.0f) == 0.0f);
    CHECK(platform::linearToSrgb(2.0f) == 1.0f);
    CHECK(platform::linearToSrgb(kInf) == 1.0f);
    CHECK(platform::linearToSrgb(-kInf) == 0.0f);
    CHECK(platform::linearToSrgb(kNaN) == 0.0f);
    // The two pieces meet at the threshold.
    CHECK(std::fabs(platform::linearToSrgb(0.0031309f) - platform::linearToSrgb(0.0031308f)) < 1e-5f);
    int decreasing = 0;
    float previous = platform::linearToSrgb(0.0f);
    for (int i = 1; i <= 100000; ++i) {
        const float current = platform::linearToSrgb(static_cast<float>(i) / 100000.0f);
        decreasing += current < previous;
        previous = current;
    }
    CHECK(decreasing == 0);
    CHECK(previous == 1.0f);
}

// --- CPU, memory, signals ------------------------------------------------------

TEST_CASE("SIMD level and width agree, CPU name is clean") {
    const std::string level = platform::simdLevel();
    const int width = platform::simdWidthFloats();
    CAPTURE(level);
    const bool known = (level == "avx512" && width == 16) || (level == "avx2" && width == 8) ||
                       (level == "sse4" && width == 4) || (level == "neon" && width == 4) ||
                       (level == "scalar" && width == 1);
    CHECK(known);
#if defined(RT_SIMD_SCALAR)
    CHECK(level == "scalar");
#endif
    const std::string name = platform::cpuName();
    CAPTURE(name);
    CHECK(!name.empty());
    CHECK(name.find('\n') == std::string::npos);
    CHECK(name.front() != ' ');
    CHECK(name.back() != ' ');
#if defined(__linux__) && (defined(__x86_64__) || defined(__i386__))
    CHECK(name != "unknown");
#endif
}

TEST_CASE("memory figures are plausible") {
#if defined(__linux__) || defined(__APPLE__)
    const size_t size = 32u << 20;
    std::vector<unsigned char> block(size);
    volatile unsigned char* touch = block.data();
    for (size_t i = 0; i < size; i += 4096) touch[i] = 1;  // volatile: the pages really get used
    CHECK(platform::peakResidentBytes() >= size);
    CHECK(platform::physicalMemoryBytes() >= size);
    CHECK(platform::physicalMemoryBytes() >= platform::peakResidentBytes());
#else
    CHECK(platform::peakResidentBytes() == 0);
#endif
}

TEST_CASE("stop signals set the flag once, keep the first, then fall back to the default") {
    platform::clearStopRequest();
    platform::installStopHandlers();
    CHECK_FALSE(platform::stopRequested());
    CHECK(platform::stopSignal() == 0);
    std::raise(SIGTERM);
    CHECK(platform::stopRequested());
    CHECK(platform::stopSignal() == SIGTERM);
    std::raise(SIGINT);
    CHECK(platform::stopSignal() == SIGTERM);
#if defined(__unix__) || defined(__APPLE__)
    // One-shot: a second Ctrl-C must be able to kill a render that does not stop.
    for (int sig : {SIGINT, SIGTERM}) {
        struct sigaction current {};
        sigaction(sig, nullptr, &current);
        const bool isDefault = current.sa_handler == SIG_DFL;
        CHECK(isDefault);
    }
#endif
    platform::clearStopRequest();
    CHECK_FALSE(platform::stopRequested());
    CHECK(platform::stopSignal() == 0);
}

}  // namespace
