// `render`: scene in, image out. Errors in the input exit 2 with one line on stderr.
#include <cstdio>
#include <cstring>
#include <exception>

#include "app/commands.h"
#include "scene/input_error.h"

int main(int argc, char** argv) {
    try {
        if (argc > 1 && std::strcmp(argv[1], "merge") == 0) return rt::mergeCommand(argc - 1, argv + 1);
        for (int i = 1; i < argc; ++i)
            if (std::strcmp(argv[i], "--bench") == 0) return rt::benchCommand(argc, argv);
        return rt::renderCommand(argc, argv);
    } catch (const rt::InputError& e) {
        std::fprintf(stderr, "render: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render: %s\n", e.what());
        return 1;
    }
}
