// Whether stderr is an interactive terminal (progress bars only go there).
#pragma once

namespace platform {

bool stderrIsTerminal();

}  // namespace platform
