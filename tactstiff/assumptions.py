"""The parameters the paper does not give: each one's plausible range and its source.

One row per assumed parameter of the paper's setup, grouped by the section it serves: the
tactile array's read-out (Sec. 4.2), the finger links (Sec. 3), the cover and the read-out
model (Sec. 4.2), the peg, fingers, contacts and servo of the grasp-lift-rotate simulation
(Sec. 5.1), the insertion (Sec. 5.2) and the fingertip-object friction (Sec. 2, 5.1).
:mod:`tactstiff.params` makes each row an :class:`~tactstiff.params.Assumption`
(``params.ASSUMED``), whose nominal is the value of the owner instance's field; this module
holds only the data, so it imports nothing.
"""

from __future__ import annotations

Row = tuple[str, str, float, float, str, str] | tuple[str, str, float, float, str, str, bool]
"""One assumed parameter: ``(owner, name, low, high, unit, source[, sensitivity])``, the
fields of :class:`tactstiff.params.Assumption` in order (``sensitivity`` False if left out)."""

ASSUMED_ROWS: tuple[Row, ...] = (
    # Sec. 4.2: the tactile array's read-out
    (
        "TACTILE_ARRAY",
        "processing_time",
        1e-3,
        5e-3,
        "s",
        "host transfer of 64 bytes and a centroid on a 1990s host: 1-5 ms per frame",
    ),
    (
        "TACTILE_ARRAY",
        "improved_processing_time",
        0.5e-3,
        2e-3,
        "s",
        "the improved electronics at half the paper's per-frame time, within a factor 2",
    ),
    (
        "TACTILE_ARRAY",
        "correction_share",
        0.0,
        1.0,
        "1",
        "gain and offset correction of one element, 10 us on a 1990s DSP (two multiply-adds "
        "and a table look-up): 0.32 of the 8 x 8's 2 ms; none to all of the processing",
    ),
    (
        "TACTILE_ARRAY",
        "improved_correction_share",
        0.0,
        1.0,
        "1",
        "the improved electronics' correction, 4 us per element: 0.256 of its 1 ms; none to "
        "all of the processing",
    ),
    # Sec. 3: finger links
    (
        "FINGER_LINKAGE",
        "proximal_length",
        50e-3,
        90e-3,
        "m",
        "two links whose annulus spans the 10 cm workspace (Sec. 4.1)",
    ),
    (
        "FINGER_LINKAGE",
        "distal_length",
        50e-3,
        90e-3,
        "m",
        "two links whose annulus spans the 10 cm workspace (Sec. 4.1)",
    ),
    ("FINGER_LINKAGE", "base_x", 15e-3, 35e-3, "m", "bases below the tip centres, mid-annulus"),
    ("FINGER_LINKAGE", "base_y", -100e-3, -70e-3, "m", "bases below the tip centres, mid-annulus"),
    # Sec. 4.2: the cover and the read-out
    (
        "TACTILE_MODEL",
        "elastic_modulus",
        0.5e6,
        2.0e6,
        "Pa",
        "Shore 20A-40A silicone rubber (cast covers of tactile arrays)",
    ),
    ("TACTILE_MODEL", "poisson_ratio", 0.45, 0.5, "1", "rubber is nearly incompressible"),
    (
        "TACTILE_MODEL",
        "contact_length",
        6e-3,
        16e-3,
        "m",
        "the handle's depth out of the grasp plane, at most the 16 mm array",
    ),
    (
        "TACTILE_MODEL",
        "element_width",
        1.5e-3,
        2.0e-3,
        "m",
        "crossed 2 mm strips with at most a 0.5 mm dead band",
    ),
    ("TACTILE_MODEL", "nominal_force", 1.0, 3.0, "N", "the grasp force (SIMULATION.grasp_force)"),
    ("TACTILE_MODEL", "full_scale_force", 0.5, 2.0, "N", "per-element range of a 1 N class array"),
    ("TACTILE_MODEL", "adc_bits", 8, 12, "bits", "array scanners of the 1990s: 8-12 bits"),
    ("TACTILE_MODEL", "offset_mean_counts", 10.0, 40.0, "counts", "baseline capacitance"),
    ("TACTILE_MODEL", "offset_spread_counts", 2.0, 10.0, "counts", "element-to-element spread"),
    ("TACTILE_MODEL", "gain_spread", 0.05, 0.3, "1", "hand-built strip overlap: 5-30 % rms"),
    (
        "TACTILE_MODEL",
        "noise_counts",
        0.5,
        2.0,
        "counts",
        "read-out noise of an 8-bit capacitive scanner: 0.5-2 counts rms",
        True,
    ),
    ("TACTILE_MODEL", "calibration_force", 0.25, 1.0, "N", "a known weight per element"),
    ("TACTILE_MODEL", "calibration_frames", 8, 128, "frames", "averaged calibration frames"),
    (
        "TACTILE_MODEL",
        "threshold",
        0.2,
        0.4,
        "1",
        "the thresholded centroid's fraction: the noisy RMS error is flat over 0.2-0.4 "
        "(notebook 03)",
    ),
    (
        "TACTILE_MODEL",
        "detection_force",
        0.03,
        0.08,
        "N",
        "above the largest noise-only peak (0.028 N in 20000 frames)",
    ),
    # Sec. 5.1: the peg, the fingers, the contacts, the servo
    (
        "SIMULATION",
        "grasp_height",
        40e-3,
        50e-3,
        "m",
        "the lever arm implied by '6 deg -> 4.7 mm' (44.96 mm), +-5 mm",
    ),
    ("SIMULATION", "com_height", 30e-3, 50e-3, "m", "pin and handle of the peg"),
    (
        "SIMULATION",
        "peg_mass",
        0.05,
        0.12,
        "kg",
        "12.7 mm steel gauge pin (about 50 g) and an aluminium handle of 0-70 g; at most the "
        "weight the 2 N grasp holds with margin",
        True,
    ),
    ("SIMULATION", "peg_inertia", 1.5e-5, 5e-5, "kg m^2", "the peg as a 65 x 20 mm box, +-50 %"),
    (
        "SIMULATION",
        "finger_mass",
        0.03,
        0.1,
        "kg",
        "effective tip mass of a direct-drive parallel-link finger",
        True,
    ),
    (
        "SIMULATION",
        "finger_damping",
        0.1,
        2.0,
        "N s/m",
        "back-EMF and bearing loss of a direct drive (little)",
        True,
    ),
    (
        "SIMULATION",
        "contact_stiffness",
        4.0e3,
        2.5e4,
        "N/m",
        "4e3: a 0.5 mm indentation at 2 N (the nominal); the hardware derivation E A / h of "
        "the 2.4 mm cover over the 2 N Hertz patch gives 1.44e4 (tactstiff.contact); 2.5e4 "
        "the cover at 2 MPa",
        True,
    ),
    (
        "SIMULATION",
        "contact_damping",
        1.3,
        8.0,
        "N s/m",
        "the derivation eta sqrt(k_n m_f) with silicone's loss factor eta 0.15 gives 4.0; "
        "eta 0.05-0.3 over the k_n range",
        True,
    ),
    (
        "SIMULATION",
        "tangential_stiffness",
        4.8e3,
        4.0e4,
        "N/m",
        "the derivation G A_eff / h gives 1.7e4 with the shear spread one layer thickness "
        "around the patch, 4.8e3 without it (tactstiff.contact); 4e4 a bonded, confined "
        "cover",
        True,
    ),
    (
        "SIMULATION",
        "tangential_damping",
        1.0,
        8.0,
        "N s/m",
        "eta sqrt(k_t m_f) with eta 0.05-0.3 (4.4 at eta 0.15, k_t 1.7e4)",
    ),
    ("SIMULATION", "sliding_damping", 0.0, 2.0, "N s/m", "viscous loss of a sliding cover"),
    ("SIMULATION", "table_stiffness", 1e4, 1e5, "N/m", "steel base corner on a steel table"),
    ("SIMULATION", "table_damping", 5.0, 50.0, "N s/m", "steel on steel, lightly damped"),
    ("SIMULATION", "table_mu", 0.15, 0.6, "1", "steel on steel, dry to lightly oiled", True),
    ("SIMULATION", "table_tangential_stiffness", 2e3, 2e4, "N/m", "stick spring of the base"),
    ("SIMULATION", "table_tangential_damping", 1.0, 10.0, "N s/m", "stick damping of the base"),
    ("SIMULATION", "approach_speed", 10e-3, 40e-3, "m/s", "a slow, careful approach"),
    ("SIMULATION", "approach_gap", 10e-3, 30e-3, "m", "fingers opened around the handle"),
    ("SIMULATION", "approach_kp", 200.0, 800.0, "N/m", "position servo of the approach"),
    ("SIMULATION", "approach_kd", 3.0, 12.0, "N s/m", "position servo of the approach"),
    (
        "SIMULATION",
        "contact_threshold",
        0.1,
        0.4,
        "N",
        "fingertip force sensors: above their noise, below the peg's 0.2 N tipping force x 2",
    ),
    (
        "SIMULATION",
        "grasp_force",
        1.5,
        3.0,
        "N",
        "a light precision grasp; at least twice the weight over 2 mu",
        True,
    ),
    (
        "SIMULATION",
        "grasp_rise_time",
        2e-3,
        30e-3,
        "s",
        "one servo tick (2 ms) to the drive's force bandwidth of a few tens of ms",
        True,
    ),
    (
        "SIMULATION",
        "b_theta",
        2.5e-3,
        7.5e-3,
        "N m s/rad",
        "derived: half the finger-level velocity-loop bound d^2 m_f / T (tactstiff.contact); "
        "the bound itself, 0.01, is unstable",
        True,
    ),
    (
        "SIMULATION",
        "k_xy",
        100.0,
        1000.0,
        "N/m",
        "commanded translational stiffness: not given; compliant object-level control",
        True,
    ),
    ("SIMULATION", "rotation_pause", 0.1, 0.5, "s", "the paper gives no timing"),
    (
        "SIMULATION",
        "rotation_amplitude_deg",
        1.0,
        2.0,
        "deg",
        "inside the carried peg's friction cones (Sec. 5.1)",
    ),
    (
        "SIMULATION",
        "tactile_latency_frames",
        1,
        2,
        "frames",
        "scan and processing of a frame before the controller reads it; at least one (the "
        "scan must end before the frame is delivered)",
        True,
    ),
    # Sec. 5.2: the insertion
    (
        "INSERTION",
        "positioning_error",
        0.05e-3,
        0.2e-3,
        "m",
        "direct-drive parallel-link fingers with no backlash",
    ),
    ("INSERTION", "slot_friction", 0.1, 0.3, "1", "hardened steel pin on steel, oiled to dry"),
    (
        "INSERTION",
        "success_target",
        0.9,
        0.99,
        "1",
        "a task's choice: 9 in 10 to 99 in 100 first attempts (the paper: 'succeeded')",
    ),
    # Sec. 2, 5.1: the fingertip-object friction
    (
        "CONTACT",
        "friction",
        0.35,
        0.6,
        "1",
        "Figure 2's 10 deg bound gives 0.453; silicone on anodised aluminium 0.35-0.6",
        True,
    ),
)
"""The rows of :data:`tactstiff.params.ASSUMED`, in its order (SI)."""
