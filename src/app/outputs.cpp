#include "app/outputs.h"

#include <filesystem>

#include "platform/image.h"
#include "scene/input_error.h"

namespace rt {

bool isFilmPath(const std::string& path) { return std::filesystem::path(path).extension() == ".film"; }

void checkOutputs(const std::vector<std::string>& paths) {
    for (const std::string& path : paths) {
        if (!isFilmPath(path) && !platform::isSupportedImageExtension(path))
            throw InputError(path + ": unknown output format (use .png, .ppm, .pfm or .film)");
        const std::string problem = platform::checkWritable(path);
        if (!problem.empty()) throw InputError(problem);
    }
}

std::string writeOutputs(const std::vector<std::string>& paths, const Film& film, const FilmInfo& info,
                         float exposure) {
    std::vector<float> rgb;
    for (const std::string& path : paths) {
        std::string problem;
        if (isFilmPath(path)) {
            problem = writeFilmFile(path, film, info);
        } else {
            if (rgb.empty()) rgb = film.resolve();
            problem = platform::writeImage(path, film.width(), film.height(), rgb.data(), exposure);
        }
        if (!problem.empty()) return problem;
    }
    return "";
}

}  // namespace rt
