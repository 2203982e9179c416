#pragma once
// The report page's fixed assets: the HTML head with its style sheet (a fmt format string whose {0}
// is the escaped scene name) and the animation script. Kept apart from the code that fills the page.
#include <string>
#include <string_view>

namespace flexlink {

const char* report_page_head();
// The animation script; `draw_more` is inserted at the end of its draw(i) (the frame f and the data D
// in scope), before the clock is set.
std::string report_script(std::string_view draw_more = {});

}  // namespace flexlink
