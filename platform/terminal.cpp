#include "platform/terminal.h"

#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

namespace platform {

bool stderrIsTerminal() {
#if defined(__unix__) || defined(__APPLE__)
    return isatty(2) == 1;
#else
    return false;
#endif
}

}  // namespace platform
