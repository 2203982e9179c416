#pragma once
// The report page's fixed assets: the HTML head with its style sheet (a fmt format string whose {0}
// is the escaped scene name) and the animation script. Kept apart from the code that fills the page.
namespace flexlink {

const char* report_page_head();
const char* report_script();

}  // namespace flexlink
