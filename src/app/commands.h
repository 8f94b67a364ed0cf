// The two commands of the `render` program. Each returns the exit status; bad
// input throws InputError (exit 2).
#pragma once

namespace rt {

int renderCommand(int argc, char** argv);  // render [SCENE] [options]
int mergeCommand(int argc, char** argv);   // render merge FILE.film... -o OUT...

}  // namespace rt
