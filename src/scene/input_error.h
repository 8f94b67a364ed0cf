// The one error type for bad user input: what() is a single line for people,
// "FILE:LINE: problem" (or "FILE: problem" when no line applies). The command line
// prints it and exits with status 2.
#pragma once
#include <stdexcept>
#include <string>

namespace rt {

class InputError : public std::runtime_error {
public:
    InputError(const std::string& file, int line, const std::string& problem)
        : std::runtime_error(format(file, line, problem)) {}
    explicit InputError(const std::string& problem) : std::runtime_error(problem) {}

private:
    static std::string format(const std::string& file, int line, const std::string& problem) {
        if (line > 0) return file + ":" + std::to_string(line) + ": " + problem;
        return file + ": " + problem;
    }
};

}  // namespace rt
