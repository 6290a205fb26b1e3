"""The locodyn single-wheel flat-impact case, built and run in ROSE.

What it models
--------------
ROSE (Deltares et al., https://github.com/PlatypusBytes/ROSE) is a Python finite-element
train-track code. This script sets up in ROSE, as closely as ROSE allows, the case that
``locodyn run --set vehicle.model=single-wheel`` runs:

* vehicle: one wheel (unsprung mass 1200 kg) under a sprung mass of 11 300 kg on a primary
  spring of 1.0 MN/m and a damper of 10 kN s/m, gravity 9.80665 m/s^2 (wheel load 122.6 kN),
  80 km/h.  In ROSE's train model this is a ``Cart`` with no mass (its DOFs are removed by
  ROSE as massless) carrying one ``Bogie`` (the sprung mass; its pitch inertia is zero, so
  ROSE removes the pitch DOF) carrying one ``Wheel``; the bogie's stiffness and damping are the
  primary suspension.
* track, per rail seat (locodyn's defaults, Zhai, Wang & Lin 2004): CN60 rail
  (E = 2.059e11 Pa, I = 3.217e-5 m^4, 60.64 kg/m, Euler-Bernoulli: ROSE's Timoshenko element
  with shear factor 0) in finite elements, ``--rail-elements-per-bay`` per sleeper bay (2 as in
  ROSE's demo); rail pads 6.5e7 N/m, 7.5e4 N s/m (massless); sleepers 125.5 kg at 0.545 m;
  ballast springs 1.3775e8 N/m, 5.88e4 N s/m; ballast masses 531.4 kg; subgrade springs
  7.75e7 N/m, 3.115e4 N s/m to a fixed base.  ROSE's own mesh helper has no ballast mass, so
  the mesh is built here from ROSE's model parts (``RailPad``, ``Sleeper``, ``Soil``) with a
  second mass layer.  Not representable: locodyn's shear springs and dampers between
  neighbouring ballast blocks (ROSE's rods act along their axis only).  No Rayleigh damping
  (locodyn has no rail damping).  The rail is a finite straight track long enough for the whole
  run plus ``--margin-m`` at both ends (locodyn uses a 128-bay periodic ring instead).
* contact: ROSE's Hertzian spring, P = (delta/G)^(3/2), with locodyn's conical-tread constant
  G = 4.57e-8 R^-0.149 for R = 0.625 m.
* wheel flat: ROSE's ``WheelFlat`` (rose/model/irregularities.py): once per revolution, for one
  time step, an irregularity of height R(1 - cos(asin(L/D))) (about L^2/(8R) = 0.18 mm for a
  30 mm flat on a 1.25 m wheel).  Note that ROSE enters it with a sign that increases the
  contact compression (a one-step bump), whereas locodyn's rounded flat is a haversine dip of
  depth L^2/(16R) = 0.09 mm, followed in wheel angle.  The first ROSE flat pass is placed where
  the centre of locodyn's flat reaches the rail (wheel angle 90 deg + asin(L/2R)).
* time integration: ROSE's implicit Newmark (average acceleration) with Newton-Raphson on the
  contact force (PuggleSolvers' ``NewmarkImplicitForce``, the solver of ROSE's demo), at
  5e-5 s, after ROSE's usual initialisation phase (5 points over 1e-4 s with the wheel at rest).
  ROSE's explicit ``ZhaiSolver`` (the method locodyn uses) is not used: swapped in here, it
  diverged (NaN wheel displacement within 0.05 s) at 5e-5 s and at 5e-6 s, because the
  consistent mass of 0.27 m rail elements (and their axial DOFs) gives far higher frequencies
  than locodyn's rail modes.

How to install ROSE for it
--------------------------
    git clone https://github.com/PlatypusBytes/ROSE /tmp/rose   # or git archive of a mirror
    python3.11 -m venv /tmp/rose-venv
    /tmp/rose-venv/bin/pip install -r /tmp/rose/requirements.txt   # or only the runtime pins:
    #   numpy==2.3.1 scipy==1.16.0 matplotlib==3.10.3 tqdm==4.67.1 gstools==1.7.0 PuggleSolvers==1.2.0
    /tmp/rose-venv/bin/pip install --no-deps /tmp/rose

Run
---
    TQDM_DISABLE=1 /tmp/rose-venv/bin/python run_rose_case.py --json /tmp/rose_case.json

It prints (and writes with ``--json``) the DOF count, the number of steps, the wall and CPU time
of the time loop and of the whole script, and the static and peak wheel-rail forces.
"""

import argparse
import json
import math
import os
import sys
import time

import numpy as np

import rose.model.train_model as rose_train_model
from rose.model.geometry import Element, Mesh, Node
from rose.model.global_system import GlobalSystem
from rose.model.irregularities import WheelFlat
from rose.model.model_part import ConstraintModelPart, Material, Section
from rose.model.soil import Soil
from rose.model.track import Rail, RailPad, Sleeper
from rose.model.train_model import Bogie, Cart, TrainModel, Wheel
from rose.model.train_track_interaction import CoupledTrainTrack
from rose.pre_process.mesh_utils import add_no_displacement_boundary_to_bottom
from solvers.base_solver import State
from solvers.newmark_solver import NewmarkImplicitForce

GRAVITY = 9.80665  # locodyn's constant; ROSE's default is 9.81

# locodyn defaults (crates/locodyn/src/track/ballasted.rs, vehicle/single_wheel.rs)
TRACK = {
    "rail_E": 2.059e11, "rail_I": 3.217e-5, "rail_mass_kg_m": 60.64, "rail_density": 7850.0,
    "pad_k": 6.5e7, "pad_c": 7.5e4,
    "sleeper_mass": 125.5, "sleeper_spacing": 0.545,
    "ballast_mass": 531.4, "ballast_k": 1.3775e8, "ballast_c": 5.88e4,
    "subgrade_k": 7.75e7, "subgrade_c": 3.115e4,
}
VEHICLE = {
    "unsprung_mass": 1200.0, "sprung_mass": 11300.0,
    "primary_k": 1.0e6, "primary_c": 1.0e4, "wheel_radius": 0.625,
}


def build_track(n_sleepers, spacing, n_el_per_bay):
    """Rail on pads, sleepers, ballast springs, ballast masses, subgrade springs, fixed base."""
    mesh = Mesh()
    n_rail = (n_sleepers - 1) * n_el_per_bay + 1
    rail_nodes = [Node(i * spacing / n_el_per_bay, 0.0, 0.0) for i in range(n_rail)]
    mesh.add_unique_nodes_to_mesh(rail_nodes)
    rail_elements = [Element([rail_nodes[i], rail_nodes[i + 1]]) for i in range(n_rail - 1)]
    mesh.fast_add_elements_to_mesh(rail_elements)

    seat_nodes = [rail_nodes[i * n_el_per_bay] for i in range(n_sleepers)]
    sleeper_nodes = [Node(i * spacing, -1.0, 0.0) for i in range(n_sleepers)]
    ballast_nodes = [Node(i * spacing, -2.0, 0.0) for i in range(n_sleepers)]
    base_nodes = [Node(i * spacing, -3.0, 0.0) for i in range(n_sleepers)]
    for nodes in (sleeper_nodes, ballast_nodes, base_nodes):
        mesh.add_unique_nodes_to_mesh(nodes)

    pad_elements = [Element([a, b]) for a, b in zip(seat_nodes, sleeper_nodes)]
    ballast_elements = [Element([a, b]) for a, b in zip(sleeper_nodes, ballast_nodes)]
    subgrade_elements = [Element([a, b]) for a, b in zip(ballast_nodes, base_nodes)]
    for elements in (pad_elements, ballast_elements, subgrade_elements):
        mesh.fast_add_elements_to_mesh(elements)
    mesh.reorder_element_ids()
    mesh.reorder_node_ids()

    material = Material()
    material.youngs_modulus = TRACK["rail_E"]
    material.poisson_ratio = 0.0
    material.density = TRACK["rail_density"]
    section = Section()
    section.area = TRACK["rail_mass_kg_m"] / TRACK["rail_density"]
    section.sec_moment_of_inertia = TRACK["rail_I"]
    section.shear_factor = 0.0  # Euler-Bernoulli

    rail = Rail()
    rail.nodes, rail.elements = rail_nodes, rail_elements
    rail.material, rail.section = material, section

    pads = RailPad()
    pads.nodes = [n for pair in zip(seat_nodes, sleeper_nodes) for n in pair]
    pads.elements = pad_elements
    pads.stiffness, pads.damping = TRACK["pad_k"], TRACK["pad_c"]

    sleepers = Sleeper()
    sleepers.nodes = sleeper_nodes
    sleepers.mass = TRACK["sleeper_mass"]

    ballast = Soil()
    ballast.nodes = [n for pair in zip(sleeper_nodes, ballast_nodes) for n in pair]
    ballast.elements = ballast_elements
    ballast.stiffness, ballast.damping = TRACK["ballast_k"], TRACK["ballast_c"]

    ballast_masses = Sleeper()
    ballast_masses.nodes = ballast_nodes
    ballast_masses.mass = TRACK["ballast_mass"]

    subgrade = Soil()
    subgrade.nodes = [n for pair in zip(ballast_nodes, base_nodes) for n in pair]
    subgrade.elements = subgrade_elements
    subgrade.stiffness, subgrade.damping = TRACK["subgrade_k"], TRACK["subgrade_c"]

    base = add_no_displacement_boundary_to_bottom(subgrade)["bottom_boundary"]

    # as in ROSE's demo: rail ends fixed axially, free vertically and in rotation
    ends = ConstraintModelPart(x_disp_dof=False, y_disp_dof=True, z_rot_dof=True)
    ends.nodes = [rail_nodes[0], rail_nodes[-1]]

    parts = [rail, pads, sleepers, ends, ballast, ballast_masses, subgrade, base]
    return mesh, rail, parts


def build_train(time_s, velocities, start_x):
    wheel = Wheel()
    wheel.mass = VEHICLE["unsprung_mass"]

    bogie = Bogie()  # the sprung mass on the primary suspension
    bogie.mass = VEHICLE["sprung_mass"]
    bogie.inertia = 0.0
    bogie.stiffness = VEHICLE["primary_k"]
    bogie.damping = VEHICLE["primary_c"]
    bogie.length = 0.0
    bogie.wheels = [wheel]
    bogie.wheel_distances = [0.0]

    cart = Cart()  # massless carrier: ROSE removes its DOFs
    cart.mass, cart.inertia, cart.stiffness, cart.damping = 0.0, 0.0, 0.0, 0.0
    cart.length = 0.0
    cart.bogies = [bogie]
    cart.bogie_distances = [0.0]

    train = TrainModel()
    train.time = time_s
    train.velocities = velocities
    train.carts = [cart]
    train.cart_distances = [start_x]
    return train


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration-s", type=float, default=10.0)
    ap.add_argument("--dt-s", type=float, default=5e-5)
    ap.add_argument("--speed-kmh", type=float, default=80.0)
    ap.add_argument("--flat-mm", type=float, default=30.0, help="flat length, 0 = no flat")
    ap.add_argument("--rail-elements-per-bay", type=int, default=2)
    ap.add_argument("--margin-m", type=float, default=20.0,
                    help="track beyond the wheel's start and end positions")
    ap.add_argument("--output-interval", type=int, default=200,
                    help="ROSE stores the full state every N steps (memory); the contact force "
                         "is recorded at every step by this script")
    ap.add_argument("--settle-s", type=float, default=0.5,
                    help="start-up time left out of the force statistics (locodyn's default)")
    ap.add_argument("--json", help="write the figures to this file")
    ap.add_argument("--force-csv", help="write time and contact force of every step")
    args = ap.parse_args()

    t_script0, c_script0 = time.perf_counter(), time.process_time()

    rose_train_model.g = GRAVITY  # the module constant ROSE's train model uses for weights

    v = args.speed_kmh / 3.6
    spacing = TRACK["sleeper_spacing"]
    travel = v * args.duration_s
    start_x = args.margin_m
    n_sleepers = int(math.ceil((2 * args.margin_m + travel) / spacing)) + 1

    # time: ROSE's initialisation phase (wheel at rest), then the run at exactly dt
    t_ini = np.linspace(0.0, 1e-4, 5)
    n_steps = int(round(args.duration_s / args.dt_s))
    t_calc = t_ini[-1] + np.arange(0, n_steps + 1) * args.dt_s
    time_s = np.concatenate((t_ini, t_calc[1:]))
    velocities = np.full(len(time_s), v)
    velocities[: len(t_ini)] = 0.0

    mesh, rail, track_parts = build_track(n_sleepers, spacing, args.rail_elements_per_bay)
    track = GlobalSystem()
    track.mesh = mesh
    track.time = time_s
    track.model_parts = track_parts

    train = build_train(time_s, velocities, start_x)

    # wheel distances exactly as ROSE computes them (TrainModel.calculate_distances)
    dist = start_x + np.cumsum(np.append(0.0, velocities[:-1] * np.diff(time_s)))
    R = VEHICLE["wheel_radius"]
    L = args.flat_mm * 1e-3
    if L > 0:
        # centre of locodyn's flat: leading edge at 90 deg of wheel rotation, + half the flat
        flat_centre = start_x + R * (math.pi / 2 + math.asin(L / (2 * R)))
        flat = WheelFlat(dist, 2 * R, L, start_position=flat_centre)
        train.irregularities_at_wheels = flat.irregularities[None, :]
        flat_height = float(-flat.irregularities.min())
    else:
        train.irregularities_at_wheels = np.zeros((1, len(time_s)))
        flat_height = 0.0
    train.use_irregularities = False

    solver = NewmarkImplicitForce(state=State(output_interval=args.output_interval))

    model = CoupledTrainTrack()
    model.g = GRAVITY
    model.train = train
    model.track = track
    model.rail = rail
    model.time = time_s
    model.initialisation_time = t_ini
    G = 4.57e-8 * R ** -0.149
    model.hertzian_contact_coef = G
    model.hertzian_power = 1.5
    model.solver = solver
    model.is_rayleigh_damping = False

    # record the contact force of every step: the last Newton iteration of a step writes last
    force = np.full(len(time_s), np.nan)
    contact = model.calculate_wheel_rail_contact_force

    def recorded_contact(t, du_wheels):
        p = contact(t, du_wheels)
        force[t] = p[0]
        return p

    model.calculate_wheel_rail_contact_force = recorded_contact

    # and the rail displacement under the wheel (ROSE: y up, so a deflection is negative)
    rail_disp = np.full(len(time_s), np.nan)
    disp_at_wheels = model.get_disp_track_at_wheels

    def recorded_disp(t, u):
        d = disp_at_wheels(t, u)
        rail_disp[t] = d[0]
        return d

    model.get_disp_track_at_wheels = recorded_disp

    # time the solver's stages (the time loop): ROSE calls solver.calculate once per stage
    stage_times = []
    calculate = solver.calculate

    def timed_calculate(*a, **kw):
        w0, c0 = time.perf_counter(), time.process_time()
        out = calculate(*a, **kw)
        stage_times.append((a[-2], a[-1], time.perf_counter() - w0, time.process_time() - c0))
        return out

    solver.calculate = timed_calculate

    model.main()

    wall_script = time.perf_counter() - t_script0
    cpu_script = time.process_time() - c_script0

    # ROSE splits the run into stages wherever the rounded time step changes (set_stage_time_ids
    # rounds to 1e-15 s, below the float spacing of t near 10 s), so the 10 s come in a few
    # stages: the time loop is the sum of all of them (the 4-step initialisation included)
    loop_wall = sum(s[2] for s in stage_times)
    loop_cpu = sum(s[3] for s in stage_times)
    run_steps = sum(s[1] - s[0] for s in stage_times) - (len(t_ini) - 1)

    t_rel = time_s - t_ini[-1]
    window = t_rel >= args.settle_s
    f = force[window]
    # static force: the median over the window, which the one-step flat spikes do not move
    static_force = float(np.nanmedian(f))
    mean_force = float(np.nanmean(f))
    peak_force = float(np.nanmax(f))
    min_force = float(np.nanmin(f))
    n_dof = int(model.total_n_dof)

    res = {
        "code": "ROSE",
        "rose_commit": os.environ.get("ROSE_COMMIT", ""),
        "solver": "NewmarkImplicitForce (beta 1/4, gamma 1/2, Newton on contact, tol 1e-5)",
        "duration_s": args.duration_s,
        "dt_s": args.dt_s,
        "steps": int(run_steps),
        "initialisation_steps": len(t_ini) - 1,
        "solver_stages": len(stage_times),
        "dof": n_dof,
        "dof_track": int(model.track.total_n_dof),
        "dof_train": int(model.train.total_n_dof),
        "sleepers": n_sleepers,
        "rail_elements": len(rail.elements),
        "track_length_m": (n_sleepers - 1) * spacing,
        "hertz_G_m_N23": G,
        "flat_length_mm": args.flat_mm,
        "flat_height_mm": flat_height * 1e3,
        "time_loop_wall_s": loop_wall,
        "time_loop_cpu_s": loop_cpu,
        "script_wall_s": wall_script,
        "script_cpu_s": cpu_script,
        "time_loop_wall_per_sim_s": loop_wall / args.duration_s,
        "static_force_kN": static_force / 1e3,
        "mean_force_kN": mean_force / 1e3,
        "peak_force_kN": peak_force / 1e3,
        "min_force_kN": min_force / 1e3,
        "rail_deflection_under_wheel_mm_median": float(-np.nanmedian(rail_disp[window])) * 1e3,
        "weight_kN": (VEHICLE["unsprung_mass"] + VEHICLE["sprung_mass"]) * GRAVITY / 1e3,
    }
    if L > 0:
        # peak of each flat pass after the settle time
        idx = np.nonzero(flat.irregularities)[0]
        peaks = []
        for i in idx:
            if t_rel[i] >= args.settle_s:
                lo, hi = max(i - 20, 0), min(i + 400, len(force))
                peaks.append(float(np.nanmax(force[lo:hi])))
        res["flat_passes_after_settle"] = len(peaks)
        res["peak_per_pass_kN_min_max"] = [min(peaks) / 1e3, max(peaks) / 1e3] if peaks else None
    print(json.dumps(res, indent=2))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(res, fh, indent=2)
    if args.force_csv:
        np.savetxt(args.force_csv, np.column_stack([t_rel, force, -rail_disp]), delimiter=",",
                   header="t_s,contact_force_N,rail_deflection_m", comments="", fmt="%.7g")
    return 0


if __name__ == "__main__":
    sys.exit(main())
