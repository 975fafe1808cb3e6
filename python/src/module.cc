// The extension module concord._concord (python/concord/__init__.py wraps it).
//
// Errors: bad arguments are TypeError (a type or dtype that does not convert
// exactly) or ValueError (shape, NaN/Inf, a broken rule; std::invalid_argument
// from the library's boundaries, io::InputError from the readers); a solver
// that ends without an answer returns its status. Nothing here aborts.

#include <pybind11/pybind11.h>

#include "bindings.h"
#include "numpy_args.h"

namespace py = pybind11;
using concord::python::ArgTypeError;
using concord::python::ArgValueError;
using concord::python::MatrixArg;

PYBIND11_MODULE(_concord, m) {
  m.doc() = "Concord: consensus control of multi-agent systems (C++ core)";
  m.attr("__version__") = CONCORD_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ArgTypeError& e) {
      PyErr_SetString(PyExc_TypeError, e.what());
    } catch (const ArgValueError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  concord::python::BindRiccati(m);
  concord::python::BindSdp(m);
  concord::python::BindDesign(m);
  concord::python::BindOnline(m);
  concord::python::BindAdaptive(m);
  // How an argument reached Eigen: True when it was mapped without a copy (docs/python.md, "Arrays").
  m.def(
      "_matrix_arg_is_mapped", [](py::handle a) { return MatrixArg(a, "a").mapped(); }, py::arg("a"));
}
