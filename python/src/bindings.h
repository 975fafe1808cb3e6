#pragma once
// The parts of the extension concord._concord, one file each (module.cc joins them).

#include <pybind11/pybind11.h>

namespace concord::python {

void BindRiccati(pybind11::module_& m);  // bind_riccati.cc: concord.riccati, concord.lqr/dlqr
void BindSdp(pybind11::module_& m);      // bind_sdp.cc: concord.sdp
void BindDesign(pybind11::module_& m);   // bind_design.cc: concord.gains, concord.design, concord.simulate
void BindOnline(pybind11::module_& m);   // bind_online.cc: concord.online, concord.robotarium

}  // namespace concord::python
