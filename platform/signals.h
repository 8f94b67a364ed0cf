// Ctrl-C and kill as a request to stop: the render loop polls stopRequested() at
// pass and tile boundaries, finishes what it holds and saves the image.
#pragma once

namespace platform {

// Handles SIGINT and SIGTERM by recording the signal. Each handler is one-shot: a
// second signal of the same kind gets the default action, so a user whose render
// does not stop soon enough can still kill it with another Ctrl-C.
void installStopHandlers();

bool stopRequested();

// The first stop signal received (SIGINT = 2, SIGTERM = 15 on Linux); 0 if none.
int stopSignal();

// Forgets a received signal (for tests, or a program that carries on after a stop).
// Handlers already spent are not reinstalled: call installStopHandlers() again.
void clearStopRequest();

}  // namespace platform
