// rths dashboard: the web page (HTML, CSS and vanilla JavaScript drawing on a canvas; no
// external resources), embedded in the binary.
#pragma once

namespace rths::dashboard {

extern const char kPage[];

}  // namespace rths::dashboard
