// SPDX-License-Identifier: GPL-2.0-or-later
#include "collapse_run.hpp"
namespace collapse { namespace dem {
int run_case(const std::string&, std::string, std::string, const std::vector<char*>&) { return 1; }
}}
