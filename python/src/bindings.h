#pragma once
// The parts of the extension concord._concord, one file each (module.cc joins them).

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "concord/models/status.h"
#include "concord/problems/command_line_contract.h"
#include "concord/problems/problem.h"

namespace concord::python {

void BindRiccati(pybind11::module_& m);   // bind_riccati.cc: concord.riccati, concord.lqr/dlqr
void BindSdp(pybind11::module_& m);       // bind_sdp.cc: concord.sdp
void BindDesign(pybind11::module_& m);    // bind_design.cc: concord.gains, concord.design, concord.simulate
void BindOnline(pybind11::module_& m);    // bind_online.cc: concord.online, concord.robotarium
void BindAdaptive(pybind11::module_& m);  // bind_adaptive.cc: concord.online's Chapter 3–5 networks (after BindOnline)

// A problem file (is_path) or the JSON text of a dict, with `--set` overrides
// (bind_design.cc; the loader's InputError is a ValueError).
problems::Problem LoadProblem(const std::string& source, bool is_path, const std::vector<std::string>& sets);

// The word a controller's status has in Python (the online QPs' words of the command line's contract).
inline std::string StatusWord(Status s) { return std::string(problems::StatusWordQp(s)); }

}  // namespace concord::python
