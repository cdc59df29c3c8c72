"""Every constant the paper gives, in one place.

Values are SI (m, N, s, Hz, rad) unless a field name says otherwise (``_deg`` for degrees).
Each dataclass docstring names the section of Son, Monteverde & Howe (1996) the value comes
from; values not printed in the paper are marked *assumed* with the reason, and each has a
plausible range and source in :data:`ASSUMED` (its rows in :mod:`tactstiff.assumptions`).

The module-level instances (``FINGERTIP``, ``PEG``, ...) are the paper's setup; build a new
instance with :func:`dataclasses.replace` to analyse another one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .assumptions import ASSUMED_ROWS

MM = 1e-3
"""One millimetre in metres."""


@dataclass(frozen=True)
class Fingertip:
    """Semi-cylindrical fingertip of the planar hand (Sec. 4.2).

    Attributes
    ----------
    core_diameter : float
        Diameter of the rigid semi-cylinder, m (25.4 mm, Sec. 4.2).
    sensor_thickness : float
        Thickness of the capacitive array wrapped on it, m (0.6 mm, Sec. 4.2).
    cover_thickness : float
        Silicone rubber coating over the array, m (2.4 mm, Sec. 4.2).
    """

    core_diameter: float = 25.4 * MM
    sensor_thickness: float = 0.6 * MM
    cover_thickness: float = 2.4 * MM

    @property
    def core_radius(self) -> float:
        """Radius of the rigid core, m (12.7 mm)."""
        return self.core_diameter / 2

    @property
    def sensor_radius(self) -> float:
        """Radius of the sensing layer (core + array), m (13.3 mm)."""
        return self.core_radius + self.sensor_thickness

    @property
    def contact_radius(self) -> float:
        """Radius of the outer contact surface, m (15.7 mm; the E example rounds it to 1.5 cm)."""
        return self.core_radius + self.sensor_thickness + self.cover_thickness


@dataclass(frozen=True)
class TactileArray:
    """Capacitive tactile array sensor (Sec. 4.2, Fig. 4; rates Sec. 5.2).

    Attributes
    ----------
    rows, cols : int
        Elements around the circumference (rows) and along the cylinder axis (cols): 8 x 8.
    pitch : float
        Element spacing in both directions, m (2 mm).
    scan_rate : float
        Whole-array sampling rate, Hz (25 Hz, Sec. 4.2 and 5.2).
    improved_scan_rate : float
        Rate an improved sensor system "should attain", Hz (200 Hz, Sec. 5.2).
    centroid_filter_cutoff : float
        Cut-off of the one-pole low-pass filter on the centroid signal, Hz (100 Hz, Sec. 5.2).
    processing_time, improved_processing_time : float
        Per-frame time outside the element scan (host transfer, localisation), s, of the
        paper's and the improved electronics. *Assumed* 2 ms and 1 ms: the paper gives only the
        rates. With them the scan-time model of :mod:`tactstiff.tactile.readout`,
        ``1 / rate = n_elements t_element + t_processing``, is calibrated so this array gives
        ``scan_rate`` and ``improved_scan_rate``.
    correction_share, improved_correction_share : float
        Share of the processing time the paper's and the improved electronics spend on the
        per-element gain and offset correction of the calibration array. *Assumed* 0.32 and
        0.256: 10 us and 4 us per element on the 8 x 8 (two multiply-adds and a table look-up
        per element on a 1990s DSP; the paper applies "gain and offset correction" to every
        element but gives no timing), i.e. 0.64 ms of 2 ms and 0.256 ms of 1 ms. A share, not
        a time, so that it holds for any configured array. The coupled read-out model of
        :mod:`tactstiff.tactile.readout` scales this part with the number of elements and
        keeps the rest of the processing time fixed.
    """

    rows: int = 8
    cols: int = 8
    pitch: float = 2.0 * MM
    scan_rate: float = 25.0
    improved_scan_rate: float = 200.0
    centroid_filter_cutoff: float = 100.0
    processing_time: float = 2.0e-3
    improved_processing_time: float = 1.0e-3
    correction_share: float = 0.32
    improved_correction_share: float = 0.256


@dataclass(frozen=True)
class Hand:
    """Two-fingered planar hand (Sec. 4.1, Fig. 3; servo rate Sec. 5.2).

    Attributes
    ----------
    fingers : int
        Number of fingers (2).
    dof_per_finger : int
        Joints per finger (2), parallel-link direct drive; tips keep constant orientation.
    workspace_diameter : float
        Roughly circular workspace in the vertical plane, m (10 cm).
    servo_rate : float
        Hand controller servo rate, Hz (500 Hz, Sec. 5.2).
    finger_type : str
        Finger kinematics of the Sec. 3 analysis: ``"parallel"`` (parallel-link, the tip keeps
        its orientation, Sec. 4.1) or ``"serial"`` (a 2R finger whose tip rotates).
    """

    fingers: int = 2
    dof_per_finger: int = 2
    workspace_diameter: float = 0.10
    servo_rate: float = 500.0
    finger_type: str = "parallel"


@dataclass(frozen=True)
class Peg:
    """Peg, handle and slot of the insertion task (Sec. 4.1, 5.1, 5.2).

    Attributes
    ----------
    diameter : float
        Precision gauge pin diameter, m (12.70 mm, Sec. 4.1).
    clearance : float
        Slot clearance (upper bound: "less than 0.01 mm"), m (Sec. 4.1).
    chamfer : float
        Chamfer width at the slot, m (0.5 mm, Sec. 5.2).
    handle_width : float
        Width of the flat parallel-sided handle the fingers hold, m (2 cm, Sec. 4.1).
    tipping_force : float
        Force that tips the standing peg (upper bound: "less than 0.2 N"), N (Sec. 5.1).
    """

    diameter: float = 12.70 * MM
    clearance: float = 0.01 * MM
    chamfer: float = 0.5 * MM
    handle_width: float = 20.0 * MM
    tipping_force: float = 0.2


@dataclass(frozen=True)
class StiffnessExample:
    """The worked stiffness-error example of Sec. 3.2.

    Attributes
    ----------
    tip_radius : float
        Fingertip radius, m (1.5 cm).
    width : float
        Object width, m (2 cm).
    tilt_deg : float
        Actual object orientation, degrees (5 deg); the controller assumes 0.
    printed_E : numpy.ndarray
        The 4x4 stiffness error matrix printed in Sec. 3.2 (3 decimals; the 0.131 entry is
        in cm, the unit the paper used).
    """

    tip_radius: float = 1.5e-2
    width: float = 2.0e-2
    tilt_deg: float = 5.0
    printed_E: np.ndarray = field(
        default_factory=lambda: np.array(
            [
                [1.000, 0.0, 0.0, 0.0],
                [0.0, 1.000, 0.0, 0.0],
                [0.131, -0.006, 1.000, 0.0],
                [0.0, 0.044, -0.044, 0.996],
            ]
        )
    )


@dataclass(frozen=True)
class PaperClaims:
    """Numbers the paper states as results, the targets of the reproduction.

    Attributes
    ----------
    typical_mu : float
        "coefficient of friction of about 1" for a typical dexterous task (Sec. 2).
    typical_band_deg : tuple of float
        Orientation uncertainty "+-15-20 degrees" for r_f ~ d and mu ~ 1 (Sec. 2).
    initial_tilt_deg : float
        Peg tipped to 14 deg from vertical when one finger touches first (Sec. 5.1).
    settled_tilt_deg : float
        Tilt after the grasp force enters the friction cones, "about 6.5 degrees" (Sec. 5.1).
    predicted_max_tilt_deg : float
        "maximum orientation angle error of 10 degrees predicted by Figure 2" (Sec. 5.1).
    insertion_tilt_deg, insertion_tip_error : float
        "six degrees of object orientation error results in a tip positional error of 4.7 mm"
        (Sec. 5.2); tip error in m.
    """

    typical_mu: float = 1.0
    typical_band_deg: tuple[float, float] = (15.0, 20.0)
    initial_tilt_deg: float = 14.0
    settled_tilt_deg: float = 6.5
    predicted_max_tilt_deg: float = 10.0
    insertion_tilt_deg: float = 6.0
    insertion_tip_error: float = 4.7 * MM


# Sec. 3 parameters


@dataclass(frozen=True)
class FingerLinkage:
    """Two-link planar finger used for the Jacobians of Sec. 3 (hand of Sec. 4.1, Fig. 3).

    The paper gives only the workspace ("roughly circular, 10 cm in diameter", Sec. 4.1), not
    the links, so the lengths and base positions are *assumed*: two 70 mm links with the
    elbow angle kept between 30 and 150 deg reach an annulus 36-135 mm from the base, 99 mm
    across, i.e. about the 10 cm workspace. The same links serve the parallel-linkage finger
    (tip translates, constant orientation) and the serial 2R comparison finger (tip rotates
    with the distal link).

    Attributes
    ----------
    proximal_length, distal_length : float
        Link lengths, m (70 mm each; assumed).
    base_x, base_y : float
        Finger 2 (right) has its base at ``(base_x, base_y)`` in the hand frame (origin midway
        between the tip centres, x towards finger 2, y up); finger 1 at ``(-base_x, base_y)``,
        m. Assumed ``(25 mm, -85 mm)``: below the tip centres of the Sec. 3.2 example grasp
        (r_f = 1.5 cm, d = 2 cm), mid-annulus.
    elbow_out : bool
        Elbows point away from the grasp (finger 1's to the left, finger 2's to the right).
    """

    proximal_length: float = 70.0 * MM
    distal_length: float = 70.0 * MM
    base_x: float = 25.0 * MM
    base_y: float = -85.0 * MM
    elbow_out: bool = True


# Sec. 4.2 parameters


HERTZ_MAX_HALF_WIDTH_RATIO = 0.5
"""Largest Hertz half-width of a tip contact, as a fraction of the tip's contact radius.
Assumed: Hertz theory takes the contact small against the radius (Johnson, *Contact
Mechanics*, 1985, sec. 4.1); at ``b = R/2`` the contact already spans 60 deg of the tip, and past
``b = R`` a flat contact is not even geometrically possible."""


@dataclass(frozen=True)
class TactileModel:
    """Forward model of the covered capacitive array and its read-out (Sec. 4.2).

    The paper gives the geometry (:class:`Fingertip`, :class:`TactileArray`) and says gain and
    offset correction is applied to every element; everything below is *assumed* where the
    paper is silent, with the reason.

    Attributes
    ----------
    elastic_modulus : float
        Young's modulus of the silicone cover, Pa (1 MPa; assumed: Shore ~30A silicone rubber).
    poisson_ratio : float
        Poisson's ratio of the cover (0.5; assumed: rubber is nearly incompressible).
    contact_length : float
        Length of the line contact along the cylinder axis, m (10 mm; assumed: the handle's
        depth out of the grasp plane is not stated; shorter than the 16 mm array so that the
        axial position is observable).
    element_width : float
        Active width of one element in both directions, m (2 mm; assumed: the crossed copper
        strips cover the 2 mm pitch, no dead band; 0 gives point sampling).
    nominal_force : float
        Normal grasp force at each fingertip, N (2 N; assumed: not stated in the paper).
    full_scale_force : float
        Element force that reaches ADC full scale at nominal gain, N (1 N; assumed).
    adc_bits : int
        ADC resolution, bits (8; assumed: typical of 1990s array scanning electronics).
    offset_mean_counts, offset_spread_counts : float
        Mean and standard deviation of the unloaded element reading, ADC counts (25, 5;
        assumed: a capacitive element has a baseline capacitance that varies element to element).
    gain_spread : float
        Standard deviation of the log of the element gain (0.15, i.e. ~15 % rms; assumed:
        strip-overlap and dielectric-thickness variation of a hand-built array).
    noise_counts : float
        Additive read-out noise per element and frame, ADC counts rms (1.0; assumed).
    calibration_force : float
        Known uniform load per element for the second calibration point, N (0.5 N; assumed;
        the first point is the unloaded array). The paper applies "gain and offset correction".
    calibration_frames : int
        Frames averaged at each calibration load (32; assumed).
    threshold : float
        Threshold of the paper's thresholded centroid, as a fraction of the frame's peak
        element, subtracted from the kept elements (0.3; assumed: the value is not stated;
        with subtraction, 0.3 is near the smallest noisy RMS error of this model from 0.5 to
        5 N, see notebook 03).
    detection_force : float
        Smallest peak element force reported as a contact, N (0.04 N; assumed: above the
        largest noise-only peak of the default sensor, 0.028 N in 20000 frames; a 10 mm line
        contact reaches it at about 0.5 N).
    sensor_seed : int
        Seed of the default sensors' gain/offset pattern and calibration (finger 1 uses it,
        finger 2 uses it + 1): a reproducibility choice, not a physical parameter.
    """

    elastic_modulus: float = 1.0e6
    poisson_ratio: float = 0.5
    contact_length: float = 10.0 * MM
    element_width: float = 2.0 * MM
    nominal_force: float = 2.0
    full_scale_force: float = 1.0
    adc_bits: int = 8
    offset_mean_counts: float = 25.0
    offset_spread_counts: float = 5.0
    gain_spread: float = 0.15
    noise_counts: float = 1.0
    calibration_force: float = 0.5
    calibration_frames: int = 32
    threshold: float = 0.3
    detection_force: float = 0.04
    sensor_seed: int = 1996

    @property
    def contact_modulus(self) -> float:
        """Plane-strain modulus ``E* = E / (1 - nu^2)`` of cover on a rigid flat, Pa."""
        return self.elastic_modulus / (1.0 - self.poisson_ratio**2)

    def max_contact_force(self, contact_radius: float) -> float:
        """Largest contact force the Hertz line-contact model holds for on a tip, N.

        The force at which the half-width ``b = sqrt(4 F R / (pi L E*))`` (Sec. 4.2) reaches
        :data:`HERTZ_MAX_HALF_WIDTH_RATIO` of the contact radius ``R``, m:
        ``F = pi L E* (ratio R)^2 / (4 R)`` (41.1 N on the paper's 15.7 mm tip).
        """
        b = HERTZ_MAX_HALF_WIDTH_RATIO * contact_radius
        return math.pi * self.contact_length * self.contact_modulus * b**2 / (4 * contact_radius)

    @property
    def adc_max(self) -> int:
        """Largest ADC reading, counts (``2**bits - 1``)."""
        return 2**self.adc_bits - 1

    @property
    def counts_per_newton(self) -> float:
        """Nominal sensitivity, counts per N of element force."""
        return (self.adc_max - self.offset_mean_counts) / self.full_scale_force


# Sec. 5 parameters


@dataclass(frozen=True)
class SimulationModel:
    """Planar grasp-lift-rotate model of Sec. 5.1 (see :mod:`tactstiff.simulation`).

    Values the paper gives carry their section; the rest are *assumed*, chosen to be physically
    plausible for the apparatus, and each is a knob the notebook varies.

    Attributes
    ----------
    tip_radius : float
        Contact radius of the covered fingertip, m (15.7 mm, Sec. 4.2).
    handle_width : float
        Width of the flat-sided handle, m (2 cm, Sec. 4.1).
    base_half_width : float
        Half the width of the base the peg stands on, m (the 12.70 mm pin's radius, Sec. 4.1).
    grasp_height : float
        Height of the tip centres above the table, m (assumed 45 mm: the grasp-to-tip lever
        implied by "6 deg -> 4.7 mm", Sec. 5.2).
    com_height : float
        Peg centre of mass above its base, m (assumed 40 mm).
    peg_mass : float
        kg (assumed 0.08 kg: 12.7 mm steel pin ~50 g plus an aluminium handle ~30 g). With
        ``base_half_width`` and ``grasp_height`` it gives a tipping force
        ``m g w / h`` = 0.11 N, below the paper's 0.2 N (Sec. 5.1).
    peg_inertia : float
        Moment of inertia about the centre of mass, kg m^2 (assumed: 80 g box 65 x 20 mm).
    finger_mass : float
        Effective tip mass of each direct-drive parallel-link finger, kg (assumed).
    finger_damping : float
        Viscous damping of each finger's drive, N s/m (assumed; direct drive has little).
    contact_stiffness, contact_damping : float
        Normal stiffness (N/m) and damping (N s/m) of the 2.4 mm silicone cover (assumed:
        0.5 mm indentation at 2 N, 4000 N/m). The hardware derivation
        (:mod:`tactstiff.contact`) gives ``E A / h`` over the 2 N Hertz patch = 1.44e4 N/m
        (0.14 mm) and, with the cover's loss factor 0.15, ``eta sqrt(k m_f)`` = 4.0 N s/m;
        both lie in the plausible range of :data:`ASSUMED`, and the stiffer cover removes
        the Fig. 6 hold bias (-0.10 deg at 4000 N/m, -0.00 deg at 1.44e4).
    tangential_stiffness, tangential_damping : float
        Stick spring of the tip-handle friction model, N/m and N s/m (assumed: 2e4 N/m,
        stiff enough that its stretch under a 2 N grasp turns the peg by less than
        0.1 deg). The derivation gives ``G A_eff / h`` = 1.7e4 N/m with the shear spread one
        layer thickness around the patch, 4.8e3 without it. It, not the frame latency,
        carries the (b) scheme's fall with the tactile rate (Sec. 5.2).
    sliding_damping : float
        Viscous loss of the silicone cover while sliding, added to Coulomb friction, N s/m
        (assumed). It sets how far a grasp started outside the cone overshoots the limit
        before it sticks again (none: as far below the limit as it started above).
    table_stiffness, table_damping, table_mu : float
        Base-corner contact with the table: N/m, N s/m, friction coefficient (assumed).
    table_tangential_stiffness, table_tangential_damping : float
        Stick spring of the base-table friction, N/m and N s/m (assumed).
    dt : float
        Integration step, s (0.5 ms: 4 steps per 500 Hz servo tick).
    approach_speed : float
        Closing speed of each finger before the grasp, m/s (assumed).
    approach_gap : float
        Initial gap between each tip and the centred handle, m (assumed).
    approach_kp, approach_kd : float
        Fingertip position servo during the approach, N/m and N s/m (assumed).
    contact_threshold : float
        Fingertip force that counts as contact, N (assumed; the paper notes the first, lighter
        contact went unnoticed, Sec. 5.1).
    grasp_force : float
        Commanded grasp (squeeze) force, N (assumed 2 N, not given in the paper): the
        :attr:`TactileModel.nominal_force` the Sec. 4.2 sensor model and its touch-error
        statistics are computed at, so the simulated grasp is the one the sensor was analysed
        for. It sets how much of the friction cone the carried peg's weight takes, ``W / 2F``
        = 0.20 of ``mu`` = 0.45 at 2 N (0.13 at 3 N), and with it the rotation the contacts
        allow (``rotation_amplitude_deg``); a harder squeeze leaves more cone but deflects the
        soft rotational stiffness further (``2 r_f F sin e / k_theta``,
        :func:`tactstiff.simulation.calculated_offset_deg`) and rolls the peg on the table to
        a larger tilt relative to the tip line, so no force gives both the paper's "about
        6.5 degrees" and a large rotation inside the cone. The squeeze leaves 7.2 deg at
        2 N, 6.6 deg at 3 N (:func:`tactstiff.simulation.squeeze_sensitivity`).
    grasp_rise_time : float
        Time for the commanded grasp force to rise from the contact threshold to
        ``grasp_force``, s (assumed 4 ms: two 500 Hz servo ticks). The hand switches to
        stiffness control when both fingertip force sensors read contact (Sec. 5.1) and
        commands its grasp-force set-point there, a step, which the finger's drive, its mass
        and the cover's compliance deliver within a couple of servo ticks. The squeeze starts
        outside the cone (14 deg) and the peg slides: a step makes it overshoot into the cone
        about as far as it started outside (a free peg settles at 6.56 deg), the paper's
        "about 6.5 degrees", while a slow ramp lets it creep quasi-statically towards the
        cone's edge. On the table at 2 N: 7.20 / 7.22 / 7.30 / 7.90 / 9.55 / 11.82 deg for
        2 ms / 4 ms / 10 ms / 30 ms / 0.1 s / 0.3 s (the 0.3 s ramp assumed before gave
        10.1 deg at 3 N). The hand's Cartesian stiffness matters as much: ``k_xy`` = 100 /
        300 / 1000 N/m gives 4.0 / 7.2 / 10.9 deg
        (:func:`tactstiff.simulation.squeeze_sensitivity`).
    k_xy, b_xy : float
        Commanded object translational stiffness (N/m) and damping (N s/m).
    k_theta, b_theta : float
        Commanded object rotational stiffness (N m/rad) and damping (N m s/rad). ``b_theta``
        is a servo design (:mod:`tactstiff.contact`): each finger's velocity loop
        is stable for ``b_theta < d^2 m_f / T`` = 0.01 at 500 Hz; half of it, 0.005, leaves a
        gain margin of 2. It sets the ceiling ``K < 2 (b_theta + b_drive d^2 / 2) / T`` =
        5.10 N m/rad of the schemes that do not feed touch back each frame, (b) at 25 Hz and
        (c) at every rate.
    k_theta_tactile : float
        Rotational stiffness used with the filtered 25 Hz tactile centroid (Fig. 6): half the
        one-axis sampled-data limit of that loop with a snapshot frame (0.12 N m/rad), a
        fifth of the full model's noise-free limit (0.29 N m/rad; both in
        ``simulation.stability``), since "the stiffness gains could not be increased to the
        level possible without tactile feedback" (Sec. 5.2).
    settle_time : float
        Time the grasp is held before lifting, s.
    lift_height, lift_time : float
        Lift of the centre of compliance, m, and its duration, s.
    rotation_pause : float
        Hold between the end of the lift and the start of the rotation, s (assumed; the paper
        gives no timing).
    rotation_amplitude_deg : float
        Desired rotation, degrees either side of vertical ("symmetric about the vertical axis",
        Sec. 5.1; the amplitude is not given): assumed 1.5 deg, chosen so both contacts stay
        inside their friction cones through the whole rotation of the carried peg. Rolling on
        the round tips turns the peg (d + 2 r_f)/d = 2.57 times faster than the line between
        the tips, so its tilt relative to that line moves 0.61 deg per degree of rotation
        (:func:`tactstiff.simulation.relative_tilt_rate`). Carried, the contacts also
        hold the weight, which narrows the cone: the relative tilt they hold is the Figure 2
        limit for ``mu - W / 2F``, 5.7 deg at 2 N (10 deg without the weight;
        :func:`tactstiff.simulation.usable_relative_tilt_deg`). The lift itself slides the
        Figure 5 grasp once, from 7.2 to 3.7 deg, as the table hands the weight to the tips;
        it then sits 4.1 deg off square to the tip line, so the rotation towards its lean
        reaches the cone after ``(5.7 - 4.1) / 0.61`` = 2.6 deg quasi-statically (about
        2.1 deg in the simulation, with the rotation's inertia and damping torques;
        :func:`tactstiff.simulation.max_rotation_amplitude_deg`). 1.5 deg leaves 3.6 % of
        the cone at the nearer contact (:func:`tactstiff.simulation.friction_margin`) and the
        kinematic error to the end; at 6 deg the contacts slide and 62 % of it is lost in
        the rotation.
    rotation_time : float
        Duration of the rotation 0 -> +A -> -A -> 0, s.
    tactile_latency_frames : int
        Frames of delay before a scanned frame reaches the controller (scan + processing).
    hold_grasp_orientation : bool
        Tactile schemes take the first sensed orientation as the desired one while the grasp
        force rises (Sec. 5.1, Fig. 6); False keeps the orientation at the switch.
    gravity : float
        m/s^2 (0 for the friction-only checks of Sec. 2).
    """

    tip_radius: float = 15.7 * MM
    handle_width: float = 20.0 * MM
    base_half_width: float = 6.35 * MM
    grasp_height: float = 45.0 * MM
    com_height: float = 40.0 * MM
    peg_mass: float = 0.08
    peg_inertia: float = 0.08 * (0.065**2 + 0.020**2) / 12
    finger_mass: float = 0.05
    finger_damping: float = 0.5
    contact_stiffness: float = 4000.0
    contact_damping: float = 4.0
    tangential_stiffness: float = 2.0e4
    tangential_damping: float = 2.0
    sliding_damping: float = 0.0
    table_stiffness: float = 2.0e4
    table_damping: float = 20.0
    table_mu: float = 0.3
    table_tangential_stiffness: float = 5000.0
    table_tangential_damping: float = 5.0
    dt: float = 0.5e-3
    approach_speed: float = 20.0 * MM
    approach_gap: float = 20.0 * MM
    approach_kp: float = 400.0
    approach_kd: float = 6.0
    contact_threshold: float = 0.25
    grasp_force: float = 2.0
    grasp_rise_time: float = 0.004
    k_xy: float = 300.0
    b_xy: float = 5.0
    k_theta: float = 0.3
    b_theta: float = 0.005
    k_theta_tactile: float = 0.06
    settle_time: float = 1.0
    lift_height: float = 30.0 * MM
    lift_time: float = 1.0
    rotation_pause: float = 0.25
    rotation_amplitude_deg: float = 1.5
    rotation_time: float = 4.0
    tactile_latency_frames: int = 1
    hold_grasp_orientation: bool = True
    gravity: float = 9.81


# Sec. 5.2 insertion parameters


def _paper_lever_arm() -> float:
    """Grasp-to-tip lever arm implied by Sec. 5.2: 4.7 mm / sin(6 deg) = 44.96 mm, in m."""
    claims = PaperClaims()
    return claims.insertion_tip_error / float(np.sin(np.radians(claims.insertion_tilt_deg)))


@dataclass(frozen=True)
class Insertion:
    """Peg-insertion error sources and the slot contact (Sec. 5.2).

    Lengths in m. The paper gives only the lever arm (indirectly); every other field is
    *assumed* and says why, so a user can put in their own hand and sensor.

    Attributes
    ----------
    lever_arm : float
        Distance from the grasp (the centre of rotation of an orientation error) to the peg
        tip, m. *Inferred*: the paper states that 6 deg gives a 4.7 mm tip error (Sec. 5.2)
        and that the lateral tip error is proportional to the sine of the angle, so
        ``L = 4.7 mm / sin 6 deg = 44.96 mm``.
    positioning_error : float
        Bound on the lateral error of the fingertips' position (the peg's translation), m.
        *Assumed* 0.1 mm: the paper gives none; direct-drive parallel-link fingers with no
        backlash (Sec. 4.1).
    slot_friction : float
        Coulomb friction between the peg and the slot walls (Whitney's wedging condition).
        *Assumed* 0.2: hardened, lightly oiled steel gauge pin on machinist's parallels.
    coverage : float
        Number of RMS deviations a budget entry covers for a random error given as an RMS
        (3: 99.7 %; ``budget.touch_tilt_error(localisation_error_rms)``).
    success_target : float
        The task's target: a hand, sensor or design inserts the peg when the lower end of the
        95 % interval of its first-attempt P(inserted) reaches it. *Assumed* 0.95 (the paper
        says only that the insertion "succeeded"): one target for the budget, the tip-error
        figure, the design study and the claims.
    """

    lever_arm: float = field(default_factory=_paper_lever_arm)
    positioning_error: float = 0.1 * MM
    slot_friction: float = 0.2
    coverage: float = 3.0
    success_target: float = 0.95


@dataclass(frozen=True)
class Contact:
    """The fingertip-object contact (Sec. 2, 5.1).

    Attributes
    ----------
    friction : float or None
        Coulomb friction between the fingertip covers and the object. The paper does not
        state it; ``None`` (*assumed*) is the value at which eqs 1-2 give Figure 2's
        "maximum orientation angle error of 10 degrees" for the 20 mm handle and 15.7 mm tips,
        0.453 (Sec. 5.1; :func:`tactstiff.friction.paper_bound_friction`).
    """

    friction: float | None = None


COVER_LOSS_FACTOR = 0.15
"""Loss factor of the silicone cover (assumed 0.15; silicone rubbers 0.05-0.3 at 10-100 Hz):
sets the contact dampings ``eta sqrt(k m_f)`` (:mod:`tactstiff.contact`)."""

FINGERTIP = Fingertip()
TACTILE_ARRAY = TactileArray()
HAND = Hand()
PEG = Peg()
STIFFNESS_EXAMPLE = StiffnessExample()
PAPER = PaperClaims()
# Sec. 3 instances
FINGER_LINKAGE = FingerLinkage()
# Sec. 4.2 instances
TACTILE_MODEL = TactileModel()
# Sec. 5 instances
SIMULATION = SimulationModel()
# Sec. 5.2 insertion instances
INSERTION = Insertion()
# The fingertip-object contact
CONTACT = Contact()

_CONFIGURABLE = (
    "FINGERTIP",
    "TACTILE_ARRAY",
    "HAND",
    "PEG",
    "FINGER_LINKAGE",
    "TACTILE_MODEL",
    "SIMULATION",
    "INSERTION",
    "CONTACT",
)


def configured(targets: dict[str, dict[str, float | int | str]]) -> dict[str, object]:
    """The parameter objects of another hand, ``{constant: object}``, from the paper's ones
    and ``{constant: {field: value}}`` in SI (:meth:`tactstiff.setup.Setup.from_config`).

    ``FINGERTIP``'s ``contact_radius`` is set through the core diameter (array and cover
    kept). Nothing here is changed: the module's instances stay the paper's.
    """
    from dataclasses import replace

    paper = {name: globals()[name] for name in _CONFIGURABLE}
    out: dict[str, object] = {}
    for name in _CONFIGURABLE:
        fields = dict(targets.get(name, {}))
        base = paper[name]
        if name == "FINGERTIP":
            tip = fields.pop("contact_radius", None)
            obj = replace(base, **fields)
            if tip is not None:
                obj = replace(
                    obj, core_diameter=2 * (tip - obj.sensor_thickness - obj.cover_thickness)
                )
            elif "cover_thickness" in fields:  # keep the paper's tip radius
                obj = replace(
                    obj,
                    core_diameter=2
                    * (base.contact_radius - obj.sensor_thickness - obj.cover_thickness),
                )
        else:
            obj = replace(base, **fields)
        out[name] = obj
    return out


# The assumed parameters: nominal (the instance's value), plausible range and its source


@dataclass(frozen=True)
class Assumption:
    """A parameter the paper does not give: its plausible range and what the range rests on.

    Attributes
    ----------
    owner : str
        Name of the module-level instance that holds it (``"SIMULATION"``, ...).
    name : str
        Field name.
    low, high : float
        Plausible range, in the field's SI unit (the nominal lies inside it).
    unit : str
        The field's unit.
    source : str
        What the nominal and the range rest on (a derivation, the hardware, a datasheet
        class).
    sensitivity : bool
        Whether the Sec. 5 sensitivity study varies it (the parameters that can move a
        Sec. 5 headline).
    """

    owner: str
    name: str
    low: float
    high: float
    unit: str
    source: str
    sensitivity: bool = False

    @property
    def nominal(self) -> float:
        """The value in force (the owner instance's field), SI."""
        value = getattr(globals()[self.owner], self.name)
        if value is None and (self.owner, self.name) == ("CONTACT", "friction"):
            return _BOUND_FRICTION
        return float(value)


_BOUND_FRICTION = 0.4532
"""The friction at which eqs 1-2 give Figure 2's 10 deg for the 20 mm handle and 15.7 mm
tips (:func:`tactstiff.friction.paper_bound_friction`, to 4 digits)."""

ASSUMED: tuple[Assumption, ...] = tuple(Assumption(*row) for row in ASSUMED_ROWS)
"""Every parameter the paper does not give, with its plausible range and source (SI)."""


def assumption(owner: str, name: str) -> Assumption:
    """The :class:`Assumption` of ``owner.name`` (``KeyError`` if it is not assumed)."""
    for a in ASSUMED:
        if (a.owner, a.name) == (owner, name):
            return a
    raise KeyError(f"{owner}.{name} is not an assumed parameter")
