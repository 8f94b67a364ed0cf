// A fresh folder under the system's temporary directory for tests that need files;
// removed with everything in it when the test ends. Tests never write to the tree.
#pragma once
#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace rt::test {

class ScratchDir {
public:
    ScratchDir() {
        namespace fs = std::filesystem;
        const auto tick = std::chrono::steady_clock::now().time_since_epoch().count();
        for (int attempt = 0; attempt < 1000; ++attempt) {
            const fs::path p = fs::temp_directory_path() /
                               ("rt-loader-test-" + std::to_string(tick) + "-" + std::to_string(attempt));
            if (fs::create_directory(p)) {
                path_ = p;
                return;
            }
        }
        throw std::runtime_error("cannot make a scratch directory");
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;

    // Writes bytes exactly as given (no newline translation); returns the full path.
    std::string write(const std::string& name, const std::string& bytes) const {
        const std::filesystem::path p = path_ / name;
        std::ofstream out(p, std::ios::binary);
        out << bytes;
        if (!out) throw std::runtime_error("cannot write " + p.string());
        return p.string();
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

}  // namespace rt::test
