"""Assembly of a :class:`~.model.Model` into the state-space system of eq (23).

For the paper's compressor the state has ``u = 31×4 + 8×2 + 2×2 = 144`` DOFs (and as many
velocities) with the full basis; a Craig–Bampton basis (:mod:`.reduction`) replaces the
``31×4`` shaft DOFs by fewer coordinates and keeps the pad and housing DOFs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .dynamics import N_DAMPER_DYN, N_PAD_DYN, SystemArrays, Workspace, make_workspace, rhs
from .fault_kernels import fault_arrays, fault_loads, fault_offsets, stator_dofs, stator_matrices
from .fault_schedule import Fault
from .looseness import PedestalLooseness
from .model import Model
from .reduction import Basis, craig_bampton, full_basis
from .squeeze_film import DamperFilmKernel
from .tilting_pad import PadFilmKernel


@dataclass(frozen=True)
class Channel:
    """One recorded output signal: name, SI unit and the group it belongs to."""

    name: str
    unit: str
    group: str


class RotorSystem:
    """The assembled equations of motion of a model.

    Parameters
    ----------
    model : Model
        The machine.
    basis : {"full", "craig_bampton"} or Basis
        Structural basis; ``"craig_bampton"`` keeps the support nodes' ``x, y`` physical and
        fixed-interface modes up to ``max_frequency`` (rad/s).
    unbalance_nodes : sequence of int
        Nodes that can carry unbalance (the model's plus any a scenario adds).
    record_nodes : sequence of int
        Extra shaft nodes whose ``x, y`` are recorded (disks, mid-span).
    faults : sequence of Fault
        The scenario's faults (:mod:`.fault_kernels`); a reduced basis represents their
        forces exactly.

    """

    def __init__(self, model: Model, basis: str | Basis = "full", max_frequency: float = 2.0e4,
                 unbalance_nodes: tuple[int, ...] = (), record_nodes: tuple[int, ...] = (),
                 faults: tuple[Fault, ...] = ()):
        self.model = model
        self.faults = tuple(faults)
        rotor = model.rotor
        M, K, C, G = rotor.matrices()
        self.n_shaft = rotor.n_dof
        self.rings = stator_dofs(rotor, self.faults)
        """Each fault's own structural DOFs ``(x, y)`` (a stator ring, a pedestal), or None."""
        names = [s.name for s in model.supports]
        self._pedestals = [(names.index(f.model.support), ring, f)
                           for f, ring in zip(self.faults, self.rings, strict=True)
                           if isinstance(f.model, PedestalLooseness)]
        self.Fg = np.pad(rotor.gravity_force(1.0, M), (0, 2 * sum(1 for r in self.rings if r)))
        for _, (_, dy), f in self._pedestals:
            self.Fg[dy] = -f.model.mass      # a pedestal's weight (a ring's is on its mount)
        self.M, self.K, self.C, self.G = stator_matrices(M, K, C, G, self.faults)
        n_dof = self.M.shape[0]
        self.support_nodes = tuple(s.node for s in model.supports)
        self.unbalance_nodes = tuple(dict.fromkeys(
            [u.node for u in model.unbalance] + list(unbalance_nodes)))
        self.record_nodes = tuple(dict.fromkeys(record_nodes))
        if isinstance(basis, Basis):
            self.basis = basis
        elif basis == "full":
            self.basis = full_basis(n_dof)
        elif basis == "craig_bampton":
            loads = [self.Fg] + [self._unit_force(n, c) for n in self.unbalance_nodes
                                 for c in (0, 1)] + fault_loads(rotor, self.K, self.faults)
            boundary = [4 * n + c for n in self.support_nodes for c in (0, 1)] + \
                list(range(self.n_shaft, n_dof))  # stator rings stay physical
            self.basis = craig_bampton(self.M, self.K, boundary, max_frequency, loads)
        else:
            raise ValueError(f"basis {basis!r}: allowed 'full', 'craig_bampton' or a Basis")
        T = self.basis.T
        # the films of the tilting pads (with their degrees of freedom) first, then the fixed
        # lobes of the journal bearings (without)
        self.pad_kernel = PadFilmKernel(tuple(s.film_bearing for s in model.film_supports))
        self.damper_kernel = DamperFilmKernel(tuple(s.damper for s in model.damper_supports))
        self.n_q = T.shape[1]
        self.n_pads = sum(len(s.tilting_pad.pads) for s in model.tilting_pad_supports)
        self.n_films = self.pad_kernel.n_pads
        self.n_dampers = self.damper_kernel.n_dampers
        self.n_u = self.n_q + 2 * self.n_pads + 2 * self.n_dampers
        self.n_y = 2 * self.n_u
        self.arrays = self._arrays()
        self.pad_kernel.damage = self.fault_state(0.0).pad_dmg

    # -- assembly -----------------------------------------------------------------------------
    def pedestals(self) -> list[tuple[int, tuple[int, int], Fault]]:
        """Each loose pedestal (:mod:`.looseness`): support index, structural DOFs, fault.

        ``(s, (x, y), fault)``: the support's index in the model, the pedestal's two DOFs in the
        structural coordinates (after the shaft's, :func:`.fault_kernels.stator_dofs`).
        """
        return self._pedestals

    def _unit_force(self, node: int, comp: int) -> np.ndarray:
        f = np.zeros(self.M.shape[0])
        f[4 * node + comp] = 1.0
        return f

    def node_rows(self, nodes: tuple[int, ...]) -> np.ndarray:
        """Rows of ``T`` giving ``x, y`` of each node in ``nodes`` from ``q``."""
        idx = [4 * n + c for n in nodes for c in (0, 1)]
        return self.basis.T[idx, :]

    def _arrays(self) -> SystemArrays:
        T = self.basis.T
        Mr = T.T @ self.M @ T
        Minv = np.linalg.inv(0.5 * (Mr + Mr.T))
        Tj = self.node_rows(self.support_nodes)
        for s, (dx, dy), _ in self.pedestals():
            # the bearing acts on the journal relative to its pedestal, its reaction on it
            Tj[2 * s] -= T[dx]
            Tj[2 * s + 1] -= T[dy]
        Tu = self.node_rows(self.unbalance_nodes)
        supports = self.model.supports
        tpb = [i for i, s in enumerate(supports) if s.tilting_pad is not None]
        films = tpb + [i for i, s in enumerate(supports) if s.journal is not None]
        dmp = [i for i, s in enumerate(supports) if s.damper is not None]
        lin = [i for i, s in enumerate(supports) if s.linear is not None]
        pad_dyn = []
        carried = {i: np.zeros((2, 2)) for i in dmp}  # pads' tangential inertia, per damper
        for i in tpb:
            brg = supports[i].tilting_pad
            for p in brg.pads:
                body = brg.pad_weight or brg.housing_acceleration
                com = brg.center_of_mass(p) if body else np.zeros(2)
                e_t = np.array([-np.sin(p.pivot_angle), np.cos(p.pivot_angle)])
                if brg.housing_acceleration and i in carried:
                    carried[i] += p.mass * np.outer(e_t, e_t)
                pad_dyn.append([p.inertia, p.mass, p.rot_stiffness, p.rot_damping,
                                p.pivot_stiffness, p.pivot_damping, np.cos(p.pivot_angle),
                                np.sin(p.pivot_angle), float(brg.pad_weight),
                                float(brg.housing_acceleration), com[0], com[1]])
        damper_dyn = []
        for i in dmp:
            dmp_i = supports[i].damper
            a = np.linalg.inv(dmp_i.housing_mass * np.eye(2) + carried[i])
            damper_dyn.append([dmp_i.housing_mass, dmp_i.centering_stiffness,
                               dmp_i.centering_damping, i, a[0, 0], a[0, 1], a[1, 1]])
        lin_kc = [[*supports[i].linear.K.ravel(), *supports[i].linear.C.ravel()] for i in lin]
        pk, dk = self.pad_kernel, self.damper_kernel
        c = lambda a: np.ascontiguousarray(a, dtype=float)  # noqa: E731
        flt = fault_arrays(self.model.rotor, self.K, supports, T, Minv, self.faults)
        return SystemArrays(
            n_q=self.n_q, AK=c(Minv @ (T.T @ self.K @ T)), AC=c(Minv @ (T.T @ self.C @ T)),
            AG=c(Minv @ (T.T @ self.G @ T)), ag=c(Minv @ (T.T @ self.Fg)), Bj=c(Minv @ Tj.T),
            Tj=c(Tj), Bu=c(Minv @ Tu.T).reshape(self.n_q, 2 * len(self.unbalance_nodes)),
            gravity=float(self.model.gravity),
            brg_support=np.array(films, dtype=np.int64),
            brg_damper=np.array([dmp.index(i) if i in dmp else -1 for i in films],
                                dtype=np.int64),
            pad_dyn=c(np.array(pad_dyn).reshape(-1, N_PAD_DYN)),
            damper_dyn=c(np.array(damper_dyn, dtype=float).reshape(-1, N_DAMPER_DYN)),
            lin_support=np.array(lin, dtype=np.int64), lin_kc=c(np.array(lin_kc).reshape(-1, 8)),
            pad_params=pk.params, pad_bearing=pk.pad_bearing, pad_node_off=pk.node_off,
            pad_trig=pk.trig, pad_weights=pk.weights, dmp_params=dk.params,
            dmp_node_off=dk.node_off, dmp_trig=dk.trig, dmp_weights=dk.weights,
            flt_kind=flt["flt_kind"], flt_par=c(flt["flt_par"]), flt_sev=c(flt["flt_sev"]),
            flt_T=c(flt["flt_T"]), flt_B=c(flt["flt_B"]), flt_K=c(flt["flt_K"]),
            flt_G=c(flt["flt_G"]), flt_sup=flt["flt_sup"], flt_pad=flt["flt_pad"])

    def fault_state(self, t: float) -> Workspace:
        """Return scratch arrays holding the faults' state at time ``t``.

        Every fault's severity (``flt_res[:, FR_SEV]``, in :attr:`faults` order), the housing
        offsets ``offs``, the pads' damage ``pad_dmg`` (:mod:`.pad_damage`) and the dampers'
        ``dmp_dmg`` (:mod:`.damper_faults`), set by the kernels' own
        :func:`.fault_kernels.fault_offsets`.  The static equilibrium and the bearing
        coefficients use the state at ``t = 0`` (the pad kernel's
        :attr:`~.tilting_pad.PadFilmKernel.damage` is its ``pad_dmg``).
        """
        w = self.workspace()
        fault_offsets(float(t), self.arrays, w)
        return w

    def workspace(self) -> Workspace:
        """Fresh scratch arrays for one integrator."""
        return make_workspace(self.arrays, len(self.unbalance_nodes))

    # -- state layout ---------------------------------------------------------------------------
    def pad_index(self, k: int) -> int:
        """Index in ``u`` of pad ``k``'s tilt δ (γ follows)."""
        return self.n_q + 2 * k

    def housing_index(self, d: int) -> int:
        """Index in ``u`` of damper ``d``'s housing ``x_sd`` (``y_sd`` follows)."""
        return self.n_q + 2 * self.n_pads + 2 * d

    def shaft_displacement(self, y: np.ndarray) -> np.ndarray:
        """Physical structural DOFs ``u_s = T q`` of state(s) ``y`` (last axis).

        The shaft's ``4 n_nodes``, then any flexible stator rings' ``x, y``.
        """
        return y[..., :self.n_q] @ self.basis.T.T

    def state_from_physical(self, us: np.ndarray, pads: np.ndarray, housings: np.ndarray,
                            vs: np.ndarray | None = None) -> np.ndarray:
        """Build a state vector from physical DOFs.

        State vector from physical shaft DOFs, pad ``(δ, γ)`` rows and housing ``(x, y)``
        rows (velocities zero unless ``vs`` gives the shaft's).
        """
        y = np.zeros(self.n_y)
        y[:self.n_q] = self.basis.to_reduced(self.M, us)
        if vs is not None:
            y[self.n_u:self.n_u + self.n_q] = self.basis.to_reduced(self.M, vs)
        y[self.n_q:self.n_q + 2 * self.n_pads] = np.asarray(pads, float).ravel()
        h0 = self.n_q + 2 * self.n_pads
        y[h0:h0 + 2 * self.n_dampers] = np.asarray(housings, float).ravel()
        return y

    def unbalance_table(self, unbalance) -> np.ndarray:
        """Build the kernel's unbalance table.

        ``(n_slots, 2)`` table of ``(U, φ)`` for the kernel from a list of
        :class:`~.model.Unbalance` (several at one node add as vectors).
        """
        tab = np.zeros((len(self.unbalance_nodes), 2))
        for u in unbalance:
            if u.node not in self.unbalance_nodes:
                raise ValueError(f"unbalance at node {u.node}: the system was built with "
                                 f"unbalance nodes {list(self.unbalance_nodes)}")
            i = self.unbalance_nodes.index(u.node)
            z = tab[i, 0] * np.exp(1j * tab[i, 1]) + u.magnitude * np.exp(1j * u.phase)
            tab[i] = abs(z), np.angle(z)
        return tab

    def evaluate(self, t: float, y: np.ndarray, ctrl: np.ndarray, unb: np.ndarray,
                 work: Workspace | None = None) -> tuple[np.ndarray, float, Workspace]:
        """``(dy/dt, min relative film, workspace)`` at one state (Python convenience)."""
        w = work if work is not None else self.workspace()
        dy = np.zeros(self.n_y)
        hmin = rhs(float(t), np.ascontiguousarray(y, float), dy, self.arrays, w, ctrl, unb)
        return dy, hmin, w
