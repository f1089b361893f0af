#pragma once
// Internal: the files `swarm view` inlines into its page, embedded at build time by
// viewer/embed.py (viewer/CMakeLists.txt): the page template and script (viewer/page/) and
// three.js from npm (tools/node/node_modules/three: build/three.core.js, build/three.module.js,
// examples/jsm/controls/OrbitControls.js). Without them at build time the three.js parts are
// empty and kHaveThree is false.
#include <string>

namespace swarm::viewer {

#ifdef SWARM_VIEWER_HAVE_THREE
inline constexpr bool kHaveThree = true;
#else
inline constexpr bool kHaveThree = false;
#endif

std::string page_html();
std::string page_js();
std::string three_core();
std::string three_module();
std::string three_orbit_controls();

}  // namespace swarm::viewer
