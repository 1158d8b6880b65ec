// What a script action (script.hpp) does to a running window (actions.cpp).
#pragma once

#include "script.hpp"
#include "session.hpp"

struct GLFWwindow;

namespace celkit::viewer {

// Applies a non-blocking action to the session; false for the blocking ones (wait, screenshot, quit),
// which the app completes once their frame is drawn.
bool apply_action(const Action& a, Session& session, GLFWwindow* window);

}  // namespace celkit::viewer
