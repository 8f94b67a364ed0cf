// What the fuzz targets share: the loaders read files, so each input becomes files in
// a private temporary folder. One input can hold several files, separated by lines
// "#8<" (a comment to every format we read): the first is the file loaded, the others
// the files it may name (a scene's mesh, a mesh's material library).
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <string_view>

namespace rt::fuzz {

// The folder, made once per process and removed at its exit; in /dev/shm where there
// is one, as every input is written there.
inline std::filesystem::path scratchFolder() {
    static char folder[64];  // no destructor: still there when the exit handler runs
    if (!folder[0]) {
        std::snprintf(folder, sizeof folder, "%s/rt-fuzz-XXXXXX",
                      std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp");
        if (!mkdtemp(folder)) std::abort();
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(folder, ec);
        });
    }
    return folder;
}

// Writes the parts of data to names (in order) in the scratch folder; a name without
// a part gets no file, so nothing of an earlier input is left. Parts beyond the names
// stay in the last file. Returns the path of the first.
inline std::string writeInput(const uint8_t* data, size_t size, std::initializer_list<const char*> names) {
    constexpr std::string_view kCut = "\n#8<\n";
    std::string_view rest(reinterpret_cast<const char*>(data), size);
    bool more = true;  // a part is left for the next name
    size_t index = 0;
    for (const char* name : names) {
        const std::filesystem::path path = scratchFolder() / name;
        std::filesystem::remove(path);
        if (!more) continue;
        const bool last = ++index == names.size();
        const size_t cut = last ? std::string_view::npos : rest.find(kCut);
        std::ofstream(path, std::ios::binary) << rest.substr(0, cut);
        more = cut != std::string_view::npos;
        if (more) rest.remove_prefix(cut + kCut.size());
    }
    return (scratchFolder() / *names.begin()).string();
}

}  // namespace rt::fuzz
