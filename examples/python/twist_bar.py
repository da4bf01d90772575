#!/usr/bin/python3
"""A co-rotational linear-elastic bar, twisted by three quarters of a turn and held
(or released), with explicit time steps; remesh.DynamicMesher keeps every
dihedral angle in 10-170 degrees after every time step.

    twist_bar.py [MESH] [-o OUT] [--twist-degrees 270] [--twist-time 1] [--release-time 0.5]
                 [--release] [--every 20] [--min-angle 10] [--max-angle 170]

State carried across remeshing with the transfer maps: per vertex the rest
position and the velocity (vertex_map), per tet the largest strain it has
seen (tet_map, a history variable). Writes OUT/frame_NNNN.vtu (meshio) and
OUT/twist.pvd. NumPy, SciPy and meshio only, besides remesh.
"""

import argparse
import pathlib

import meshio
import numpy as np

import remesh

HERE = pathlib.Path(__file__).resolve().parent
RHO, YOUNG, POISSON, DAMPING = 1.0, 200.0, 0.3, 2.0  # density, Young's modulus, Poisson's ratio, 1/s
MU = YOUNG / (2 * (1 + POISSON))
LAM = YOUNG * POISSON / ((1 + POISSON) * (1 - 2 * POISSON))


def edges(points, tets):
    """Ds: the (m, 3, 3) edge matrices [x1-x0, x2-x0, x3-x0] (columns)."""
    x = points[tets]
    return np.stack([x[:, 1] - x[:, 0], x[:, 2] - x[:, 0], x[:, 3] - x[:, 0]], axis=2)


def shortest_height(points, tets):
    """The smallest tet height: 3 V / (largest face area)."""
    ds = edges(points, tets)
    a, b, c = ds[:, :, 0], ds[:, :, 1], ds[:, :, 2]
    faces = np.stack([np.cross(a, b), np.cross(b, c), np.cross(c, a), np.cross(b - a, c - a)], axis=1)
    volume = np.einsum("ij,ij->i", np.cross(a, b), c) / 6.0
    return (3 * volume / (0.5 * np.linalg.norm(faces, axis=2).max(axis=1))).min()


class Rest:
    """What the forces need from the rest shape: inverse edge matrices and volumes."""

    def __init__(self, rest, tets, current):
        dm = edges(rest, tets)
        # A remeshed tet's rest shape comes from interpolated rest positions:
        # where the twist sheared the material it can be inverted (hence |det|)
        # or flat. A (nearly) flat one starts unstressed from its current shape.
        now = edges(current, tets)
        flat = np.abs(np.linalg.det(dm)) < 1e-2 * np.abs(np.linalg.det(now))
        dm[flat] = now[flat]
        self.dm_inv = np.linalg.inv(dm)
        self.volume = np.abs(np.linalg.det(dm)) / 6.0
        self.mass = np.zeros(len(rest))  # lumped: a quarter of each tet's mass at its vertices
        np.add.at(self.mass, tets.ravel(), np.repeat(RHO * self.volume / 4, 4))


def forces(x, tets, rest):
    """Co-rotational linear elasticity: F = R S (polar), stress from the
    rotated-back strain S - I, nodal forces -V P Dm^-T."""
    f_grad = edges(x, tets) @ rest.dm_inv
    u, _, vt = np.linalg.svd(f_grad)
    flip = np.linalg.det(u @ vt) < 0  # a proper rotation even for a (momentarily) inverted tet
    u[flip, :, 2] *= -1
    r = u @ vt
    strain = 0.5 * (np.swapaxes(r, 1, 2) @ f_grad + np.swapaxes(f_grad, 1, 2) @ r) - np.eye(3)
    stress = 2 * MU * strain + LAM * np.trace(strain, axis1=1, axis2=2)[:, None, None] * np.eye(3)
    h = -rest.volume[:, None, None] * (r @ stress) @ np.swapaxes(rest.dm_inv, 1, 2)
    f = np.zeros_like(x)
    for k in range(3):
        np.add.at(f, tets[:, k + 1], h[:, :, k])
    np.add.at(f, tets[:, 0], -h.sum(axis=2))
    return f, np.linalg.norm(strain, axis=(1, 2))


def rotated(points, degrees, center):
    """Points rotated about the line through center parallel to x."""
    a = np.radians(degrees)
    y, z = points[:, 1] - center[1], points[:, 2] - center[2]
    out = points.copy()
    out[:, 1] = center[1] + np.cos(a) * y - np.sin(a) * z
    out[:, 2] = center[2] + np.sin(a) * y + np.cos(a) * z
    return out


def write_frame(out, frame, r, velocity, max_strain, frames):
    name = f"frame_{frame:04d}.vtu"
    mesh = remesh.to_meshio(r.points, r.tets, point_data={"velocity": velocity},
                            cell_data={"max_strain": max_strain, "remeshed": r.changed_tets.astype(np.int32)})
    meshio.write(out / name, mesh)
    frames.append(name)
    entries = "".join(f'    <DataSet timestep="{i}" file="{n}"/>\n' for i, n in enumerate(frames))
    (out / "twist.pvd").write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                                   f"  <Collection>\n{entries}  </Collection>\n</VTKFile>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mesh", nargs="?", default=HERE.parents[1] / "tests" / "data" / "bar_delaunay.node")
    ap.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("out/python_twist"))
    ap.add_argument("--twist-degrees", type=float, default=270.0)
    ap.add_argument("--twist-time", type=float, default=1.0, help="seconds of twisting")
    ap.add_argument("--release-time", type=float, default=0.5, help="seconds after the twist")
    # Let go of the right end after the twist. The fast unwinding that follows
    # outruns what the rest positions carried by the vertex map can describe
    # (a remeshed tet's rest shape is only right where the deformation is
    # near affine across it): with it the mesh grows and the explicit time
    # step shrinks until the run stalls.
    ap.add_argument("--release", action="store_true", help="let the right end go after the twist")
    ap.add_argument("--every", type=int, default=20, help="write every N-th time step")
    ap.add_argument("--min-angle", type=float, default=10.0, help="dihedral bounds the mesher keeps (degrees)")
    ap.add_argument("--max-angle", type=float, default=170.0)
    a = ap.parse_args()
    a.output.mkdir(parents=True, exist_ok=True)

    mesh = remesh.read(a.mesh)
    # Start from a well-shaped mesh (a Delaunay input has slivers).
    points, tets, _ = remesh.improve(mesh.points, mesh.tets)
    lo, hi = points.min(axis=0), points.max(axis=0)
    center, end = (lo + hi) / 2, 0.1 * (hi[0] - lo[0])
    left, right = points[:, 0] <= lo[0] + end, points[:, 0] >= hi[0] - end
    mesher = remesh.DynamicMesher(points, tets, fixed=left | right, min_angle=a.min_angle,
                                   max_angle=a.max_angle)
    points, tets = mesher.points, mesher.tets  # (the mesher's numbering: the input's, tets positive)

    rest_x, x = points.copy(), points.copy()  # per vertex: rest and current positions
    velocity = np.zeros_like(x)
    max_strain = np.zeros(len(tets))  # per tet: the largest strain norm so far
    rest = Rest(rest_x, tets, x)
    wave_speed = np.sqrt((LAM + 2 * MU) / RHO)
    t, step, frames, released = 0.0, 0, [], False
    while t < a.twist_time + a.release_time:
        # Explicit (symplectic Euler) step, within the CFL limit of the current mesh.
        dt = 0.3 * shortest_height(x, tets) / wave_speed
        f, strain = forces(x, tets, rest)
        max_strain = np.maximum(max_strain, strain)
        velocity += dt * f / rest.mass[:, None]
        velocity *= 1 - DAMPING * dt
        x = x + dt * velocity
        t += dt
        left, right = rest_x[:, 0] <= lo[0] + end, rest_x[:, 0] >= hi[0] - end
        x[left], velocity[left] = rest_x[left], 0.0
        if t < a.twist_time or not a.release:  # the right end turns at a constant rate, then stays
            x[right] = rotated(rest_x[right], a.twist_degrees * min(t / a.twist_time, 1.0), center)
            velocity[right] = 0.0
        elif not released:  # --release: let go of the right end
            mesher.set_fixed(left)
            released = True

        r = mesher.step(x)  # repair the tets whose angles left the bounds
        if r.status != "unchanged":
            rest_x, velocity = r.vertex_map @ rest_x, r.vertex_map @ velocity
            max_strain = r.tet_map @ max_strain
            x, tets = r.points, r.tets
            rest = Rest(rest_x, tets, x)
        if step % a.every == 0:
            write_frame(a.output, len(frames), r, velocity, max_strain, frames)
            print(f"t={t:6.3f} s  step {step:5d}  {len(tets)} tets  dihedral {r.stats['min_dihedral']:.1f}-"
                  f"{r.stats['max_dihedral']:.1f}  remeshed {100 * mesher.cumulative_remeshed_volume:.2f} %",
                  flush=True)
        step += 1
    write_frame(a.output, len(frames), r, velocity, max_strain, frames)
    print(f"{step} time steps, {len(frames)} frames in {a.output}")


if __name__ == "__main__":
    main()
