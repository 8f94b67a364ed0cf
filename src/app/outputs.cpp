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

StreamedOutputs::StreamedOutputs(const std::vector<std::string>& paths, int width, int height, float exposure)
    : checksum_(width, height), height_(height) {
    for (const std::string& path : paths) {
        writers_.push_back(
            std::make_unique<platform::ImageWriter>(path, platform::imageFormatOf(path), width, height, exposure));
        if (error_.empty()) error_ = writers_.back()->error();
    }
}

bool StreamedOutputs::addBand(const Film& band) {
    if (!error_.empty()) return false;
    checksum_.addRows(band);
    rowsDone_ += band.height();
    const std::vector<float> rgb = band.resolve();
    for (const auto& writer : writers_) {
        if (!writer->writeRows(band.height(), rgb.data())) {
            error_ = writer->error();
            return false;
        }
    }
    return true;
}

std::string StreamedOutputs::finish() {
    if (!error_.empty()) return error_;
    checksum_.addEmptyRows(height_ - rowsDone_);
    for (const auto& writer : writers_)
        if (!writer->writeBlackRows(height_ - rowsDone_) || !writer->finish()) return error_ = writer->error();
    return error_;
}

}  // namespace rt
