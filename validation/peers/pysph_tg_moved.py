"""PySPH's `taylor_green` example with its particle lattice moved by a quarter
spacing along x and y, so that no row of particles lies on the flow's mirror lines
x, y = 1/4, 3/4 (validation/taylor-green/README.md). The velocity and pressure are
set to the exact solution at the moved positions; everything else is the example's.

Run by pysph_taylor_green.py inside the PySPH virtual environment.
"""

import numpy as np

from pysph.examples.taylor_green import TaylorGreen, exact_solution, U


class MovedTaylorGreen(TaylorGreen):
    def create_particles(self):
        arrays = super().create_particles()
        fluid = arrays[0]
        q = 0.25 * self.dx
        fluid.x[:] += q
        fluid.y[:] += q
        b = -8.0 * np.pi**2 / self.options.re
        u, v, p = exact_solution(U=U, b=b, t=0.0, x=fluid.x, y=fluid.y)
        fluid.u[:] = u
        fluid.v[:] = v
        fluid.p[:] = p
        return arrays


if __name__ == "__main__":
    app = MovedTaylorGreen()
    app.run()
    app.post_process(app.info_filename)
