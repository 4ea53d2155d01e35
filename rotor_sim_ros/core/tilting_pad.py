"""Nonlinear tilting-pad bearing (paper Sec. II): film thickness, pad pressure and forces.

Per pad, the film thickness and its derivatives are eqs (7)–(9),

    h̄ = 1 − X̄ cos θ − Ȳ sin θ − (m − γ̄) cos(θ − θp) − δ̄ sin(θ − θp)                  (7)
    ∂h̄/∂t = −Ẋ/Cp cos θ − Ẏ/Cp sin θ + γ̇/Cp cos(θ − θp) − δ̇ R/Cp sin(θ − θp)          (8)·ω
    ∂h̄/∂θ = X̄ sin θ − Ȳ cos θ + (m − γ̄) sin(θ − θp) − δ̄ cos(θ − θp)                  (9)

with ``X̄ = X/Cp`` (journal centre relative to the bearing housing), ``γ̄ = γ/Cp``,
``δ̄ = δ a/Cp`` and ``m = 1 − Cb/Cp``.  ``a`` is the lever arm of the tilt: the paper's pad
tilts about a point of its face, ``a = R`` (``pivot_location="face"``); a pad rocking on a
pivot on its back, at radius ``R + t`` for a pad of thickness ``t``, has ``a = R + t``
(``"back"``): a rotation ``δ`` about a pivot at radius ``a`` on the ray ``θp`` moves the pad
face at ``θ`` radially by ``−a δ sin(θ − θp)``, whatever the face radius.  Eq (5) is solved
by :mod:`.film` with the Ng–Pan–Elrod factors of :mod:`.turbulence` at every node
(``Re_h = ρ R ω h/μ``) or laminar ``kx = kz = 12``.
Forces, with the axial profile integrated (``∫ (1 − |z̄|ⁿ) dz = L n/(n+1)``) and reported as the
force of the film **on the journal** (minus eqs (10)–(11)):

    F_x = −R L n/(n+1) ∫ p cos θ dθ,   F_y = −R L n/(n+1) ∫ p sin θ dθ
    F_p = R L n/(n+1) ∫ p dθ                   (12; ``pivot_force="printed"``)
    F_p = R L n/(n+1) ∫ p cos(θ − θp) dθ       (``pivot_force="projected"``: the generalised
                                                 force of the pad's radial DOF, ∂h/∂γ)
    M_p = R L n/(n+1) ∫ p (−a sin(θ − θp)) dθ  (13; the generalised force of δ, ∂h/∂δ)

with ``p = p̃ μ R²/Cp²``.  Each pad moves as ``M_pad γ̈ + c_piv γ̇ + k_piv γ = F_p`` and
``I_pad δ̈ + c_rot δ̇ + k_rot δ = M_p`` (eq (23)/(24)), ``I_pad`` about the same pivot point
as the kinematics; the pivot passes ``k_piv γ + c_piv γ̇`` radially and the film's tangential
force ``R L n/(n+1) ∫ p sin(θ − θp) dθ`` rigidly to the housing.  Body forces on the pads (their
weight and, in a damper, the housing's acceleration) are added by :mod:`.dynamics`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._jit import njit
from .film import (
    CAV_NONE,
    CAVITATION_MODELS,
    N_FACTOR_ROWS,
    N_SOLVER_ROWS,
    T_COS,
    T_SIN,
    W_COS,
    W_SIN,
    WORK_DH,
    WORK_DIA,
    WORK_DU,
    WORK_DV,
    WORK_H,
    WORK_HT,
    WORK_IKX,
    WORK_IKZ,
    WORK_RATE,
    WORK_RHS,
    WORK_SUB,
    WORK_SUP,
    FilmKernel,
    assemble_load,
    assemble_matrix,
    axial_factors,
    element_weights,
    factor_fixed_set,
    no_positive_load,
    set_unloaded,
    solve_factored,
    solve_film,
    subtract_matrix_change,
)
from .pad_damage import DMG_SHARE, healthy_damage, wear_profile
from .turbulence import RE_MAX, inverse_kx_kz, inverse_kx_kz_slope

PIVOT_FORCE_MODELS = ("printed", "projected")
PIVOT_LOCATIONS = ("face", "back")
STEEL_DENSITY = 7850.0


@dataclass(frozen=True)
class Pad:
    """One tilting pad: geometry (rad, m), inertia and pivot/rotational support.

    ``offset`` is the pivot position as a fraction of the arc from the leading edge (where the
    journal surface enters the pad); ``preload`` is ``m = 1 − Cb/Cp``; ``inertia`` is about the
    bearing's pivot point (:attr:`TiltingPadBearing.pivot_location`); ``thickness`` (m, 0 when
    not known) places the pad's centre of mass, which its body forces need.
    """

    pivot_angle: float
    arc: float
    offset: float
    preload: float
    mass: float
    inertia: float
    pivot_stiffness: float
    pivot_damping: float
    rot_stiffness: float
    rot_damping: float
    thickness: float = 0.0

    @property
    def leading_edge(self) -> float:
        """Angle of the leading edge θ1, rad."""
        return self.pivot_angle - self.offset * self.arc

    @property
    def trailing_edge(self) -> float:
        """Angle of the trailing edge θ2, rad."""
        return self.leading_edge + self.arc


def pad_mass_properties(radius: float, pad_clearance: float, length: float, arc: float,
                        offset: float, thickness: float, density: float = STEEL_DENSITY,
                        pivot_location: str = "face") -> tuple[float, float]:
    """Mass (kg) and moment of inertia about the pivot (kg·m²) of a pad of annular-sector shape.

    The pad spans ``arc`` between radii ``Ri = R + Cp`` and ``Ro = Ri + thickness`` over the
    bearing length; the pivot sits at ``offset`` of the arc, on the pad's face (radius ``R``,
    the tilt point of eqs (7) and (13)) or on its back (radius ``R + thickness``), as
    :func:`pivot_radius`.  The inertia about the pivot is ``I_O − m r_c² + m d²`` with
    ``I_O = ρ L arc (Ro⁴ − Ri⁴)/4``, the centroid radius
    ``r_c = 2 (Ro³ − Ri³) sin(arc/2) / (3 (Ro² − Ri²) arc/2)`` and ``d`` the centroid–pivot
    distance.
    """
    ri = radius + pad_clearance
    ro = ri + thickness
    mass = density * length * 0.5 * arc * (ro**2 - ri**2)
    i_o = density * length * arc * (ro**4 - ri**4) / 4.0
    dr, dt = pad_centroid(radius, pad_clearance, arc, offset, thickness, pivot_location)
    rc = centroid_radius(ri, ro, arc)
    return float(mass), float(i_o - mass * rc**2 + mass * (dr * dr + dt * dt))


def pivot_radius(radius: float, thickness: float, pivot_location: str) -> float:
    """Radius of the pad's pivot point, m: ``R`` on the face (the paper), ``R + t`` on the back."""
    if pivot_location not in PIVOT_LOCATIONS:
        raise ValueError(f"pivot_location {pivot_location!r}: allowed {PIVOT_LOCATIONS}")
    return radius + (thickness if pivot_location == "back" else 0.0)


def centroid_radius(ri: float, ro: float, arc: float) -> float:
    """Centroid radius of an annular sector between radii ``ri`` and ``ro`` over ``arc``, m."""
    return 2.0 * (ro**3 - ri**3) * np.sin(0.5 * arc) / (3.0 * (ro**2 - ri**2) * 0.5 * arc)


def pad_centroid(radius: float, pad_clearance: float, arc: float, offset: float,
                 thickness: float, pivot_location: str) -> tuple[float, float]:
    """Centre of mass of a pad relative to its pivot point, ``(radial, tangential)``, m.

    Components along ``e_r = (cos θp, sin θp)`` and ``e_t = (−sin θp, cos θp)`` at the pivot
    angle: the centroid lies on the mid-arc ray, ``(0.5 − offset) arc`` from the pivot.
    """
    ri = radius + pad_clearance
    rc = centroid_radius(ri, ri + thickness, arc)
    alpha = (0.5 - offset) * arc
    return (rc * np.cos(alpha) - pivot_radius(radius, thickness, pivot_location),
            rc * np.sin(alpha))


@dataclass(frozen=True)
class SolidContact:
    """What takes over where a film closes to its contact threshold (contact as a state).

    Where the film thickness ``h`` falls to ``h_c``, the contact threshold or
    :data:`FILM_FLOOR` of the clearance if thicker, the surfaces touch: the contact pressure
    ``p_c = k_a (h_c − h) + c_a max(−ḣ, 0)`` (``k_a`` Pa/m, ``c_a`` Pa·s/m, an
    elastic foundation of the bearing lining, on the whole bearing length) adds to the film's,
    the film itself stays at ``h_c``, and on a pad Coulomb friction ``μ`` of the contact force
    opposes the journal's surface speed; the pad's pivot carries its reaction.
    """

    stiffness: float = 1.0e13
    damping: float = 1.0e8
    friction: float = 0.15


FILM_FLOOR = 0.02
"""Where contact is a state, the surfaces touch at the contact threshold or at this fraction of
the clearance, whichever is thicker (the asperities of real surfaces touch at a few µm): the
fluid film is solved with at least this thickness, and the solid contact's overlap counts from
it."""


@dataclass(frozen=True)
class TiltingPadBearing:
    """A tilting-pad journal bearing at shaft node ``node`` (Table 1 is the paper's example).

    ``pad_clearance`` is ``Cp`` (common to all pads); each pad's preload fixes its ``Cb``.
    ``axial_exponent`` is ``n`` of eq (4) (the paper uses 2.25 at ``L/D = 1``).
    """

    node: int
    diameter: float
    length: float
    pad_clearance: float
    viscosity: float
    density: float
    pads: tuple[Pad, ...]
    n_elements: int = 30
    axial_exponent: float = 2.25
    turbulence: bool = True
    cavitation: str = "reynolds"
    pivot_force: str = "printed"
    pivot_location: str = "face"
    pad_weight: bool = False
    housing_acceleration: bool = False
    contact_threshold: float = 0.0
    contact: SolidContact | None = None

    def __post_init__(self) -> None:
        if self.pivot_location not in PIVOT_LOCATIONS:
            raise ValueError(f"pivot_location {self.pivot_location!r}: allowed "
                             f"{PIVOT_LOCATIONS}")
        needs = [k for k, on in (("pad_weight", self.pad_weight),
                                 ("housing_acceleration", self.housing_acceleration),
                                 ("pivot_location='back'", self.pivot_location == "back"))
                 if on]
        if needs and any(p.thickness <= 0.0 for p in self.pads):
            raise ValueError(f"{', '.join(needs)} needs every pad's thickness (> 0 m) to place "
                             "its pivot or centre of mass")

    @property
    def radius(self) -> float:
        """Journal radius R, m."""
        return 0.5 * self.diameter

    def tilt_arm(self, pad: Pad) -> float:
        """Lever arm ``a`` of the pad's tilt in eqs (7), (8), (13): its pivot radius, m."""
        return pivot_radius(self.radius, pad.thickness, self.pivot_location)

    def center_of_mass(self, pad: Pad) -> np.ndarray:
        """Pad centre of mass relative to its pivot point, ``(x, y)`` in the bearing frame, m."""
        dr, dt = pad_centroid(self.radius, self.pad_clearance, pad.arc, pad.offset,
                              pad.thickness, self.pivot_location)
        c, s = np.cos(pad.pivot_angle), np.sin(pad.pivot_angle)
        return np.array([dr * c - dt * s, dr * s + dt * c])

    @property
    def bearing_clearance(self) -> float:
        """Bearing (assembled) clearance ``Cb = Cp (1 − m)`` of the first pad, m."""
        return self.pad_clearance * (1.0 - self.pads[0].preload)

    def node_angles(self, pad: Pad) -> np.ndarray:
        """Return the ``n_elements + 1`` node angles of a pad, leading to trailing edge.

        A film round the whole journal (:func:`periodic_film`, the fixed lobe of a grooveless
        journal bearing) has ``n_elements`` nodes, the trailing edge being the leading one.
        """
        if periodic_film(pad):
            return pad.leading_edge + np.arange(self.n_elements) * (2.0 * np.pi /
                                                                     self.n_elements)
        return np.linspace(pad.leading_edge, pad.trailing_edge, self.n_elements + 1)

    def forces(self, journal: np.ndarray, pads: np.ndarray, speed: float) -> BearingForces:
        """Film forces for one journal/pad state (a convenience over :class:`PadFilmKernel`).

        ``journal = (X, Y, Ẋ, Ẏ)`` relative to the housing (m, m/s); ``pads`` is
        ``(n_pads, 4)`` of ``(δ, γ, δ̇, γ̇)`` (rad, m, rad/s, m/s); ``speed`` ω in rad/s.
        """
        kern = PadFilmKernel((self,))
        return kern.evaluate(np.asarray(journal, float).reshape(1, 4),
                             np.asarray(pads, float).reshape(-1, 4), speed)


def periodic_film(pad: Pad) -> bool:
    """Tell whether a film spans the whole journal (an arc of 2π): periodic, without edges.

    Only a fixed lobe (:mod:`.journal_bearing`) can: a tilting pad's arc is below 360°.
    """
    return pad.arc >= 2.0 * np.pi * (1.0 - 1e-12)


def solid_params(contact: SolidContact | None, clearance: float, unit: float,
                 n: float, friction: bool = True) -> list[float]:
    """Kernel columns of a film's solid contact: ``(k̃, c̃, μ, on)``, or ``(k̃, c̃, on)``.

    ``k̃``, ``c̃`` give the contact's ``p̃`` per unit of ``−h̄`` and of ``−∂h̄/∂t`` (1/s):
    ``p_c/(μR²/C²)`` with the film's axial-profile factor ``(n+1)/n`` undone (the contact acts
    on the whole length).  ``None`` (stop on contact) gives zeros.  Without ``friction`` (a
    damper's housing, which does not turn) the friction column ``μ`` is left out.
    """
    if contact is None:
        k = c = mu = on = 0.0
    else:
        f = (n + 1.0) / n / unit
        k, c, mu, on = (contact.stiffness * clearance * f, contact.damping * clearance * f,
                        contact.friction, 1.0)
    return [k, c, mu, on] if friction else [k, c, on]


def m_matrix(axial: float, dth: float, b1: float, turbulent: bool) -> bool:
    """Tell whether the film matrix of eq (5) is an M-matrix for every film shape.

    Whether the film matrix of eq (5) is an M-matrix for every film shape: its off-diagonal
    ``−a + c`` is negative when ``axial Δθ²/6 · max(1/kz)/min(1/kx) < B1`` over the admitted
    Reynolds range (then ``A⁻¹ ≥ 0`` and a film with no positive load carries no pressure).
    """
    if turbulent:
        ix_min = inverse_kx_kz(RE_MAX)[0]
        ratio = (1.0 / 12.0) / ix_min
    else:
        ratio = 1.0
    return axial * dth * dth / 6.0 * ratio < b1


@dataclass(frozen=True)
class BearingForces:
    """Result of a pad-film evaluation, arrays over pads (SI).

    ``fx, fy``: force of each pad's film on the journal; ``fp``: pivot (pad) force, positive
    in compression; ``mp``: moment about the pivot; ``ft``: tangential film force carried by the
    pivot; ``h_min``: minimum film thickness; ``pressure``: nodal pressure per pad (Pa) and
    ``theta`` the node angles.
    """

    fx: np.ndarray
    fy: np.ndarray
    fp: np.ndarray
    mp: np.ndarray
    ft: np.ndarray
    h_min: np.ndarray
    theta: list
    pressure: list

    @property
    def total(self) -> np.ndarray:
        """Total force of the bearing on the journal ``(Fx, Fy)``, N."""
        return np.array([self.fx.sum(), self.fy.sum()])


# Layout of the pad kernels (the scratch ``work`` rows are :mod:`.film`'s ``WORK_*``).
# columns of the per-pad parameter table
# (P_ARM: the tilt's lever arm a; P_CONTACT: the contact threshold, m)
# (P_KC, P_CC: the solid contact's stiffness and damping in p̃ per unit of −h̄ and −∂h̄/∂t,
# P_MU its friction, P_SOLID 1 when contact is a state, 0 when it stops the run;
# P_PERIODIC 1 for a film round the whole journal, :func:`periodic_film`)
(P_PRELOAD, P_CP, P_ARM, P_DTH, P_B1, P_B2, P_AXIAL, P_RE, P_SCALE, P_TURB, P_CAV, P_MMATRIX,
 P_CONTACT, P_KC, P_CC, P_MU, P_SOLID, P_PERIODIC) = range(18)
N_PAD_PARAMS = 18
# rows of the nodal tables after film's (cos θ, sin θ): trig (cos, sin of θ − θp), weights
T_COS_PIVOT, T_SIN_PIVOT = 2, 3
W_FP, W_MP, W_FT = 2, 3, 4
# columns of the per-pad result table; the first N_PAD_OUTPUTS are the film's outputs, the
# rows of pad_film_derivatives
PAD_FX, PAD_FY, PAD_FP, PAD_MP, PAD_FT, PAD_HMIN, PAD_ITER = range(7)
N_PAD_RESULTS = 7
N_PAD_OUTPUTS = 5
# inputs of pad_film_derivatives (its columns): positions, then their rates from PAD_RATE
PAD_X, PAD_Y, PAD_DELTA, PAD_GAMMA = range(4)
PAD_RATE = 4
N_PAD_INPUTS = 8


class PadFilmKernel(FilmKernel):
    """Flat arrays describing every pad of a list of bearings, for the batched kernel.

    One film per pad (:class:`.film.FilmKernel`); bearing ``b`` owns pads
    ``pad_bearing == b``.
    """

    def __init__(self, bearings: tuple[TiltingPadBearing, ...]):
        rows, bearing_of, trig, weights, theta, unit = [], [], [], [], [], []
        for b_idx, brg in enumerate(bearings):
            b1, b2, ax_frac = axial_factors(brg.axial_exponent)
            r = brg.radius
            for pad in brg.pads:
                th = brg.node_angles(pad)
                tp = pad.pivot_angle
                dth = th[1] - th[0]
                cp = brg.pad_clearance
                scale = r * brg.length * ax_frac * brg.viscosity * r * r / (cp * cp)
                axial = 3.0 * (brg.diameter / brg.length) ** 2
                arm = brg.tilt_arm(pad)
                rows.append([pad.preload, cp, arm, dth, b1, b2, axial,
                             brg.density * r * cp / brg.viscosity, scale,
                             1.0 if brg.turbulence else 0.0, CAVITATION_MODELS[brg.cavitation],
                             1.0 if m_matrix(axial, dth, b1, brg.turbulence) else 0.0,
                             brg.contact_threshold] + solid_params(
                                 brg.contact, cp, brg.viscosity * r * r / (cp * cp),
                                 brg.axial_exponent) + [float(periodic_film(pad))])
                fp = (lambda t: np.ones_like(t)) if brg.pivot_force == "printed" else \
                    (lambda t, tp=tp: np.cos(t - tp))
                w = element_weights(th, [np.cos, np.sin, fp,
                                         lambda t, tp=tp, a=arm: -a * np.sin(t - tp),
                                         lambda t, tp=tp: np.sin(t - tp)],
                                    periodic=periodic_film(pad))
                weights.append(w * scale)
                trig.append(np.stack([np.cos(th), np.sin(th), np.cos(th - tp), np.sin(th - tp)]))
                theta.append(np.arctan2(trig[-1][T_SIN], trig[-1][T_COS]) % (2 * np.pi))
                unit.append(brg.viscosity * r * r / (cp * cp))
                bearing_of.append(b_idx)
        super().__init__(rows, N_PAD_PARAMS, trig, weights, theta, unit)
        self.bearings = bearings
        self.pad_bearing = np.array(bearing_of, dtype=np.int64)
        self.damage = healthy_damage(len(rows))
        """The pads' damage state (:mod:`.pad_damage`) of the evaluations: healthy unless a
        system with pad faults sets its static state."""

    @property
    def n_pads(self) -> int:
        """Number of pads (films) over all bearings."""
        return self.n_films

    def args(self) -> tuple:
        """Return the constant arguments of :func:`pad_films`, in order."""
        return (self.params, self.pad_bearing, self.node_off, self.trig, self.weights,
                self.damage)

    def evaluate(self, journal: np.ndarray, pads: np.ndarray, speed: float,
                 cavitation: str | None = None) -> BearingForces:
        """Evaluate all pads for journal and pad states.

        Evaluate all pads for journal states ``(n_bearings, 4)`` and pad states
        ``(n_pads, 4)``; returns a :class:`BearingForces` over all pads.  ``cavitation``
        overrides the bearings' cavitation model for this evaluation.
        """
        res, pres = self.buffers(N_PAD_RESULTS)
        args = self.args()
        if cavitation is not None:
            params = self.params.copy()
            params[:, P_CAV] = CAVITATION_MODELS[cavitation]
            args = (params,) + args[1:]
        pad_films(np.ascontiguousarray(journal, dtype=float), np.ascontiguousarray(pads, float),
                  float(speed), *args, res, pres, self.work, self.fixed)
        return BearingForces(res[:, PAD_FX], res[:, PAD_FY], res[:, PAD_FP], res[:, PAD_MP],
                             res[:, PAD_FT], res[:, PAD_HMIN], list(self.theta),
                             self.pressures(pres))

    def geometry(self, journal: np.ndarray, pads: np.ndarray
                 ) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
        """Film geometry of every pad (eqs (7)–(9), by :func:`pad_film_geometry`).

        For journal states ``(n_bearings, 4)`` and pad states ``(n_pads, 4)`` (as
        :meth:`evaluate`), per pad ``(θ, h, ∂h̄/∂θ, ∂h̄/∂t)``: the node angles (rad, as
        :attr:`BearingForces.theta`), the film thickness ``h = Cp h̄`` (m, eq (7)), ``∂h̄/∂θ``
        (eq (9)) and ``∂h̄/∂t`` (1/s, eq (8)).
        """
        journal = np.ascontiguousarray(journal, dtype=float).reshape(-1, 4)
        pads = np.ascontiguousarray(pads, dtype=float).reshape(-1, 4)
        out = []
        for k, s in enumerate(self.slices):
            pad_film_geometry(k, journal, pads, self.params, self.pad_bearing, self.node_off,
                              self.trig, self.damage, self.work)
            nn = s.stop - s.start
            h, dh, ht = (self.work[row, :nn].copy() for row in (WORK_H, WORK_DH, WORK_HT))
            out.append((self.theta[k], h * self.params[k, P_CP], dh, ht))
        return out


@njit
def pad_film_geometry(k, journal, pads, params, pad_bearing, node_off, trig, damage, work):
    """Film thickness and its derivatives on pad ``k``.

    Film of pad ``k``: ``h̄``, ``∂h̄/∂θ``, ``∂h̄/∂t`` (eqs (7)–(9)) at its nodes, in the
    ``work`` rows ``WORK_H``, ``WORK_DH``, ``WORK_HT``, with the pad's wear
    (:func:`.pad_damage.wear_profile` of ``damage``); returns the smallest ``h̄``.
    """
    b = pad_bearing[k]
    m = params[k, P_PRELOAD]
    cp = params[k, P_CP]
    r = params[k, P_ARM]
    x = journal[b, 0] / cp
    y = journal[b, 1] / cp
    xd = journal[b, 2] / cp
    yd = journal[b, 3] / cp
    dl = pads[k, 0] * r / cp
    gm = pads[k, 1] / cp
    dld = pads[k, 2] * r / cp
    gmd = pads[k, 3] / cp
    o0 = node_off[k]
    nn = node_off[k + 1] - o0
    h = work[WORK_H, :nn]
    dh = work[WORK_DH, :nn]
    ht = work[WORK_HT, :nn]
    hmin = 1e300
    for i in range(nn):
        c = trig[T_COS, o0 + i]
        s = trig[T_SIN, o0 + i]
        cpv = trig[T_COS_PIVOT, o0 + i]
        spv = trig[T_SIN_PIVOT, o0 + i]
        w, dw = wear_profile(damage, k, i, nn, params[k, P_DTH])
        h[i] = 1.0 - x * c - y * s - (m - gm) * cpv - dl * spv + w
        dh[i] = x * s - y * c + (m - gm) * spv - dl * cpv + dw
        ht[i] = -xd * c - yd * s + gmd * cpv - dld * spv
        hmin = min(hmin, h[i])
    return hmin


@njit
def pad_film_turbulence(k, omega, params, node_off, work):
    """Turbulence factors on pad ``k``.

    ``1/kx``, ``1/kz`` (eqs (1a)–(1.3), laminar if turbulence is off) at the nodes of pad
    ``k`` from ``h̄`` in ``work[WORK_H]``, into ``work[WORK_IKX]``, ``work[WORK_IKZ]``.
    """
    nn = node_off[k + 1] - node_off[k]
    h = work[WORK_H, :nn]
    ikx = work[WORK_IKX, :nn]
    ikz = work[WORK_IKZ, :nn]
    if params[k, P_TURB] > 0.0:
        re_fac = params[k, P_RE] * abs(omega)
        for i in range(nn):
            ikx[i], ikz[i] = inverse_kx_kz(re_fac * h[i])
    else:
        for i in range(nn):
            ikx[i] = 1.0 / 12.0
            ikz[i] = 1.0 / 12.0


@njit
def pad_film_state(k, journal, pads, omega, params, pad_bearing, node_off, trig, damage, work):
    """Film state of pad ``k``: geometry and turbulence.

    :func:`pad_film_geometry` and, for an open film, :func:`pad_film_turbulence`; returns
    the smallest ``h̄``.
    """
    hmin = pad_film_geometry(k, journal, pads, params, pad_bearing, node_off, trig, damage,
                             work)
    if hmin > 0.0:
        pad_film_turbulence(k, omega, params, node_off, work)
    return hmin


@njit
def pad_outputs(weights, o0, nn, p, out):
    """Integrate a nodal pressure field of a pad into ``out = (F_x, F_y, F_p, M_p, F_t)``.

    Eqs (10)–(13) for the field ``p`` on nodes ``o0 … o0+nn`` (the force on the journal, minus
    eqs (10)–(11)).
    """
    fx = 0.0
    fy = 0.0
    fp = 0.0
    mp = 0.0
    ft = 0.0
    for i in range(nn):
        j = o0 + i
        fx -= weights[W_COS, j] * p[i]
        fy -= weights[W_SIN, j] * p[i]
        fp += weights[W_FP, j] * p[i]
        mp += weights[W_MP, j] * p[i]
        ft += weights[W_FT, j] * p[i]
    out[PAD_FX] = fx
    out[PAD_FY] = fy
    out[PAD_FP] = fp
    out[PAD_MP] = mp
    out[PAD_FT] = ft


@njit
def _pad_load(k, omega, params, work, nn, rhs):
    """Load of eq (5) on pad ``k`` from its film rate ``½ ω ∂h̄/∂θ + ∂h̄/∂t`` (``WORK_RATE``)."""
    f = work[WORK_RATE, :nn]
    for i in range(nn):
        f[i] = 0.5 * omega * work[WORK_DH, i] + work[WORK_HT, i]
    assemble_load(f, params[k, P_DTH], params[k, P_B2], params[k, P_PERIODIC] > 0.0, rhs)


@njit
def pad_films(journal, pads, omega, params, pad_bearing, node_off, trig, weights, damage, out,
              pressure, work, fixed):
    """Batched pad films: pressure and forces of every pad (eqs (5), (7)–(13)).

    ``journal[b] = (X, Y, Ẋ, Ẏ)`` of bearing ``b`` relative to its housing; ``pads[k] =
    (δ, γ, δ̇, γ̇)``; ``damage[k]`` the pad's damage (:mod:`.pad_damage`: its wear, and the
    share of its forces its film carries).  Writes ``out[k] = (Fx, Fy, Fp, Mp, Ft, h_min,
    iterations)`` and the nodal ``p̃`` into ``pressure``.  A pad whose film closes (``h̄ ≤ 0``
    at a node) gets zero forces and its (non-positive) ``h_min``; the caller turns that into a
    contact event.  A missing pad (share 0) gets zero forces and the film thickness to where
    its face would be.
    """
    for k in range(params.shape[0]):
        o0 = node_off[k]
        nn = node_off[k + 1] - o0
        hmin = pad_film_geometry(k, journal, pads, params, pad_bearing, node_off, trig, damage,
                                 work)
        out[k, PAD_HMIN] = hmin * params[k, P_CP]
        share = damage[k, DMG_SHARE]
        if share == 0.0:
            for o in (PAD_FX, PAD_FY, PAD_FP, PAD_MP, PAD_FT, PAD_ITER):
                out[k, o] = 0.0
            continue
        p = pressure[o0:o0 + nn]
        sub = work[WORK_SUB, :nn]
        dia = work[WORK_DIA, :nn]
        sup = work[WORK_SUP, :nn]
        rhs = work[WORK_RHS, :nn]
        cav = int(params[k, P_CAV])
        periodic = params[k, P_PERIODIC] > 0.0
        touch = solid_threshold(params[k, P_CONTACT] / params[k, P_CP])
        solid = params[k, P_SOLID] > 0.0 and hmin <= touch
        if solid:
            floor_film(work[WORK_H, :nn], touch)
        unloaded = hmin <= 0.0 and not solid
        if unloaded:
            for i in range(nn):
                p[i] = 0.0
        else:
            _pad_load(k, omega, params, work, nn, rhs)
            if cav != CAV_NONE and params[k, P_MMATRIX] > 0.0 and no_positive_load(rhs, periodic):
                # a film without positive load carries no pressure (M-matrix): no need for the
                # turbulence factors, the matrix or a solve
                set_unloaded(rhs, periodic, p, fixed[o0:o0 + nn])
                unloaded = True
        if unloaded:
            for o in (PAD_FX, PAD_FY, PAD_FP, PAD_MP, PAD_FT, PAD_ITER):
                out[k, o] = 0.0
            if not solid:
                continue
        else:
            pad_film_turbulence(k, omega, params, node_off, work)
            assemble_matrix(work[WORK_H, :nn], work[WORK_IKX, :nn], work[WORK_IKZ, :nn],
                            params[k, P_DTH], params[k, P_B1], params[k, P_AXIAL], periodic,
                            sub, dia, sup)
            it = solve_film(sub, dia, sup, rhs, periodic, cav, p, fixed[o0:o0 + nn],
                            work[:N_SOLVER_ROWS, :nn])
            pad_outputs(weights, o0, nn, p, out[k, :N_PAD_OUTPUTS])
            out[k, PAD_ITER] = it
        if solid:
            _pad_contact(k, omega, journal, pads, params, pad_bearing, node_off, trig, weights,
                         damage, work, out)
        if share != 1.0:
            for o in range(N_PAD_OUTPUTS):
                out[k, o] *= share


@njit
def solid_threshold(threshold):
    """``h̄`` at which the surfaces touch: the contact threshold, at least :data:`FILM_FLOOR`."""
    return max(threshold, FILM_FLOOR)


@njit
def floor_film(h, touch):
    """Hold a closing film at ``touch`` (``h̄``, :func:`solid_threshold`)."""
    for i in range(h.shape[0]):
        if h[i] < touch:
            h[i] = touch


@njit
def _pad_contact(k, omega, journal, pads, params, pad_bearing, node_off, trig, weights, damage,
                 work, out):
    """Add the solid contact of pad ``k`` (:class:`SolidContact`) to its outputs.

    The contact pressure at the nodes whose film (recomputed, unfloored) is at or below the
    threshold, integrated with the pad's force weights, and the friction of its normal force
    on the journal (opposing the surface speed) with its reaction on the pad.
    """
    o0 = node_off[k]
    nn = node_off[k + 1] - o0
    pad_film_geometry(k, journal, pads, params, pad_bearing, node_off, trig, damage, work)
    thr = solid_threshold(params[k, P_CONTACT] / params[k, P_CP])
    pc = work[WORK_RATE, :nn]
    for i in range(nn):
        pen = thr - work[WORK_H, i]
        pc[i] = 0.0
        if pen > 0.0:
            pc[i] = params[k, P_KC] * pen + params[k, P_CC] * max(-work[WORK_HT, i], 0.0)
    c = work[WORK_DIA, :N_PAD_OUTPUTS]
    pad_outputs(weights, o0, nn, pc, c)
    # the contact pressure acts on the whole length, the weights carry the film's n/(n+1):
    # P_KC and P_CC already undo it
    _add_contact(k, omega, params, trig, o0, c, out[k])


@njit
def _pivot_angle(trig, o0):
    """``(cos θp, sin θp)`` of the pad whose first node is ``o0``, from its node's angles."""
    c0 = trig[T_COS, o0]
    s0 = trig[T_SIN, o0]
    cpv = trig[T_COS_PIVOT, o0]
    spv = trig[T_SIN_PIVOT, o0]
    return c0 * cpv + s0 * spv, s0 * cpv - c0 * spv


@njit
def _add_contact(k, omega, params, trig, o0, c, target):
    """Add a contact's integrated pressure ``c`` (pad outputs) and its friction to ``target``.

    The friction ``μ`` of the contact force on the journal opposes its surface speed (the
    force turned by +90° for ``Ω > 0``); the pad takes its reaction, of which the pivot carries
    the component along the pad's tangential direction ``(−sin θp, cos θp)``.
    """
    mu = params[k, P_MU] * (1.0 if omega >= 0.0 else -1.0)
    ctp, stp = _pivot_angle(trig, o0)
    fx, fy = c[PAD_FX], c[PAD_FY]
    target[PAD_FX] += fx - mu * fy
    target[PAD_FY] += fy + mu * fx
    target[PAD_FP] += c[PAD_FP]
    target[PAD_MP] += c[PAD_MP]
    target[PAD_FT] += c[PAD_FT] - mu * (fy * stp + fx * ctp)


@njit
def _pad_contact_derivatives(k, omega, params, node_off, trig, weights, work, out):
    """Add the derivatives of pad ``k``'s solid contact (:func:`_pad_contact`) to ``out[k]``.

    ``∂p̃_c/∂x = −k̃ ∂h̄/∂x`` at the nodes in contact (and ``−c̃ ∂ḣ̄/∂ẋ`` where they close),
    with the friction of the contact force; the film state is that of :func:`pad_film_state`.
    """
    o0 = node_off[k]
    nn = node_off[k + 1] - o0
    cp = params[k, P_CP]
    thr = solid_threshold(params[k, P_CONTACT] / cp)
    dp = work[WORK_RATE, :nn]
    s_h = work[WORK_DU, :nn]
    s_dh = work[WORK_DV, :nn]
    c = work[WORK_DIA, :N_PAD_OUTPUTS]
    for col in (PAD_X, PAD_Y, PAD_RATE + PAD_X, PAD_RATE + PAD_Y):
        _unit_sensitivity(col, trig, o0, nn, cp, s_h, s_dh)
        for i in range(nn):
            dp[i] = 0.0
            if thr - work[WORK_H, i] > 0.0:
                if col < PAD_RATE:
                    dp[i] = -params[k, P_KC] * s_h[i]
                elif -work[WORK_HT, i] > 0.0:
                    dp[i] = -params[k, P_CC] * s_h[i]
        pad_outputs(weights, o0, nn, dp, c)
        _add_contact(k, omega, params, trig, o0, c, out[k, :, col])


@njit
def _unit_sensitivity(c, trig, o0, nn, cp, s_h, s_dh):
    """Nodal film sensitivities of a unit journal input ``c``.

    The change of ``h̄`` and ``∂h̄/∂θ`` (eqs (7), (9)) per unit ``X`` or ``Y``, or of ``∂h̄/∂t``
    (eq (8)) per unit ``Ẋ`` or ``Ẏ`` (``c − PAD_RATE``); the tilt's and the pivot's follow
    from them (:func:`_tilt_and_pivot_columns`).
    """
    along_x = c % PAD_RATE == PAD_X
    for i in range(nn):
        j = o0 + i
        if along_x:
            s_h[i] = -trig[T_COS, j] / cp
            s_dh[i] = trig[T_SIN, j] / cp
        else:
            s_h[i] = -trig[T_SIN, j] / cp
            s_dh[i] = -trig[T_COS, j] / cp


@njit
def pad_film_derivatives(journal, pads, omega, params, pad_bearing, node_off, trig, weights,
                         damage, fixed, out, pressure, work):
    """Exact derivatives of the pad outputs for the cavitated set.

    Derivatives of ``(F_x, F_y, F_p, M_p, F_t)`` for the cavitated set ``fixed`` of the last
    :func:`pad_films` call: ``out[k, o, c]`` for the inputs
    ``c = (X, Y, δ, γ, Ẋ, Ẏ, δ̇, γ̇)``.

    With the set fixed, eq (5) on the free nodes is ``A(h) p = b(h', ḣ)``, so
    ``∂p/∂x = A⁻¹ (∂b/∂x − (∂A/∂x) p)``: a position changes ``h̄`` and ``∂h̄/∂θ`` by the nodal
    sensitivities of eqs (7), (9) (``∂A/∂x`` through ``d(h̄³/k)/dh̄``, Ng–Pan–Elrod factors
    included), a rate only the load through eq (8).  Each of the journal's columns (``X, Y``
    and their rates) is one solve with the factors of the free set; the tilt's and the pivot's
    are combinations of them (:func:`_tilt_and_pivot_columns`); the pad's share (``damage``)
    scales them.
    """
    for k in range(params.shape[0]):
        o0 = node_off[k]
        nn = node_off[k + 1] - o0
        for o in range(N_PAD_OUTPUTS):
            for c in range(N_PAD_INPUTS):
                out[k, o, c] = 0.0
        share = damage[k, DMG_SHARE]
        if share == 0.0:
            continue
        hmin = pad_film_state(k, journal, pads, omega, params, pad_bearing, node_off, trig,
                              damage, work)
        fx_set = fixed[o0:o0 + nn]
        wetted = False
        for i in range(nn):
            if not fx_set[i]:
                wetted = True
        touch = solid_threshold(params[k, P_CONTACT] / params[k, P_CP])
        solid = params[k, P_SOLID] > 0.0 and hmin <= touch
        floored = work[N_FACTOR_ROWS, :nn]   # a solver row free here: 1 where h̄ is held
        if solid:
            # the film as pad_films solved it: held at the touching thickness, where a position
            # no longer moves it
            h_all = work[WORK_H, :nn]
            for i in range(nn):
                floored[i] = 1.0 if h_all[i] < touch else 0.0
            floor_film(h_all, touch)
            pad_film_turbulence(k, omega, params, node_off, work)
        elif hmin <= 0.0:
            continue  # a closed film stopping the run: no derivatives
        if wetted:
            _pad_film_columns(k, omega, params, node_off, trig, weights, fixed, out, pressure,
                              work, solid, floored)
        if solid:
            pad_film_geometry(k, journal, pads, params, pad_bearing, node_off, trig, damage,
                              work)
            _pad_contact_derivatives(k, omega, params, node_off, trig, weights, work, out)
        _tilt_and_pivot_columns(k, trig, o0, params[k, P_ARM], out)
        if share != 1.0:
            for o in range(N_PAD_OUTPUTS):
                for c in range(N_PAD_INPUTS):
                    out[k, o, c] *= share


@njit
def _pad_film_columns(k, omega, params, node_off, trig, weights, fixed, out, pressure, work,
                      solid, floored):
    """Compute the film part of :func:`pad_film_derivatives` for pad ``k`` (state in ``work``).

    With ``solid`` the nodes ``floored`` are held at the touching thickness: positions do not
    move their ``h̄``.
    """
    o0 = node_off[k]
    nn = node_off[k + 1] - o0
    fx_set = fixed[o0:o0 + nn]
    cp = params[k, P_CP]
    dth = params[k, P_DTH]
    b1 = params[k, P_B1]
    b2 = params[k, P_B2]
    axial = params[k, P_AXIAL]
    h = work[WORK_H, :nn]
    ikx = work[WORK_IKX, :nn]
    ikz = work[WORK_IKZ, :nn]
    sub = work[WORK_SUB, :nn]
    dia = work[WORK_DIA, :nn]
    sup = work[WORK_SUP, :nn]
    rhs = work[WORK_RHS, :nn]
    du = work[WORK_DU, :nn]
    dv = work[WORK_DV, :nn]
    re_fac = params[k, P_RE] * abs(omega)
    turbulent = params[k, P_TURB] > 0.0
    for i in range(nn):
        h2 = h[i] * h[i]
        sx = 0.0
        sz = 0.0
        if turbulent:
            sx, sz = inverse_kx_kz_slope(re_fac * h[i])
        du[i] = 3.0 * h2 * ikx[i] + h2 * h[i] * sx * re_fac
        dv[i] = 3.0 * h2 * ikz[i] + h2 * h[i] * sz * re_fac
    _pad_load(k, omega, params, work, nn, rhs)
    periodic = params[k, P_PERIODIC] > 0.0
    assemble_matrix(h, ikx, ikz, dth, b1, axial, periodic, sub, dia, sup)
    fac = work[:N_FACTOR_ROWS, :nn]
    factor_fixed_set(sub, dia, sup, fx_set, periodic, fac)
    p0 = pressure[o0:o0 + nn]
    solve_factored(fac, rhs, fx_set, periodic, p0)
    dp = work[WORK_DH, :nn]     # ∂h̄/∂θ is not needed any more: reuse as the column
    s_h = work[WORK_HT, :nn]    # sensitivity of h̄ (positions) or of ∂h̄/∂t (rates)
    tmp = work[WORK_RATE, :nn]  # sensitivity of ∂h̄/∂θ (positions)
    for c in (PAD_X, PAD_Y, PAD_RATE + PAD_X, PAD_RATE + PAD_Y):
        _unit_sensitivity(c, trig, o0, nn, cp, s_h, tmp)
        if c < PAD_RATE:
            if solid:
                for i in range(nn):
                    if floored[i] > 0.0:
                        s_h[i] = 0.0
            # load of ½ ω δ(∂h̄/∂θ), minus the matrix change times the pressure
            for i in range(nn):
                tmp[i] *= 0.5 * omega
            assemble_load(tmp, dth, b2, periodic, rhs)
            subtract_matrix_change(du, dv, s_h, p0, dth, b1, axial, periodic, rhs)
        else:
            assemble_load(s_h, dth, b2, periodic, rhs)
        solve_factored(fac, rhs, fx_set, periodic, dp)
        pad_outputs(weights, o0, nn, dp, out[k, :, c])


@njit
def _tilt_and_pivot_columns(k, trig, o0, r, out):
    """Fill pad ``k``'s tilt and pivot columns of ``out`` from its journal columns.

    The tilt and the pivot move ``h̄`` through ``cos(θ − θp)``, ``sin(θ − θp)`` (eq (7)),
    combinations of the journal's ``cos θ``, ``sin θ``: with the pivot angle ``θp`` their
    sensitivities, and so every output's derivative (film and contact, linear in them), are
    ``δ = a (cos θp · Y − sin θp · X)`` and ``γ = −(cos θp · X + sin θp · Y)``, positions and
    rates alike.
    """
    cos_p, sin_p = _pivot_angle(trig, o0)
    for base in (0, PAD_RATE):
        for o in range(N_PAD_OUTPUTS):
            ox = out[k, o, base + PAD_X]
            oy = out[k, o, base + PAD_Y]
            out[k, o, base + PAD_DELTA] = r * (cos_p * oy - sin_p * ox)
            out[k, o, base + PAD_GAMMA] = -(cos_p * ox + sin_p * oy)


__all__ = ["Pad", "TiltingPadBearing", "SolidContact", "FILM_FLOOR", "BearingForces",
           "PadFilmKernel", "pad_films",
           "pad_film_state", "pad_film_derivatives",
           "pad_mass_properties", "pad_centroid", "pivot_radius", "periodic_film",
           "PIVOT_FORCE_MODELS",
           "PIVOT_LOCATIONS"]
