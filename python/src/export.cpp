// ricimaf._core.export_robot: the robot of a Params as URDF or MJCF text (docs/export.md,
// ricimaf/io/robot_export.hpp); ricimaf.export (python/ricimaf/_export.py) wraps it.
#include <string>

#include <pybind11/pybind11.h>

#include "ricimaf/io/robot_export.hpp"

#include "common.hpp"

namespace ricimaf_py {

void bind_export(py::module_ &m) {
  m.def(
      "export_robot",
      [](const PyParams &p, const std::string &format, const std::string &source) {
        return ricimaf::io::export_robot(p.params.drive(), ricimaf::io::robot_format(format), source);
      },
      py::arg("params"), py::arg("format"), py::arg("source") = "",
      R"doc(The robot of `params` as a URDF ("urdf") or MJCF ("mjcf") model, as text: the bodies of
docs/model.md section 6 with their masses [kg], mass centres [m] and inertias [kg m^2], the joints named
as the coordinates x, y, psi, theta_r, theta_l, sigma, theta_c, the rotor's N^2 J_m on the wheels
(docs/export.md). `source` is named in the file's first comment. Raises ValueError for another
format or inertias no rigid body has.)doc");
}

} // namespace ricimaf_py
