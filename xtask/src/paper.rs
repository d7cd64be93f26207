//! What the paper reports, case by case, and what we say about the difference.
//!
//! Every number here is read from the paper's Section 5 text (the figures carry no other numbers
//! we could read reliably). The explanations are ours; each names the unstated parameter or typo a
//! gap comes from, and the sensitivity table of `docs/reproduction.md` gives the evidence.

/// One number the paper reports.
pub(crate) struct Reported {
    /// Stable identifier, `section-case-quantity`.
    pub(crate) id: &'static str,
    /// `5.1` or `5.2`.
    pub(crate) section: &'static str,
    /// The case as the paper names it.
    pub(crate) case: &'static str,
    /// `coverage` or `quality_ratio`.
    pub(crate) quantity: &'static str,
    /// The paper's value, percent.
    pub(crate) paper: f64,
    /// The scenario file (under `scenarios/paper/`, without `.toml`) that reproduces it.
    pub(crate) scenario: &'static str,
    /// Where the paper states it.
    pub(crate) source: &'static str,
}

/// Every number Section 5 reports.
pub(crate) const REPORTED: &[Reported] = &[
    Reported {
        id: "5.1-case4-near-gv-r0.1-quality_ratio",
        section: "5.1",
        case: "case 4, start near the centre, GV, r^u = 0.1",
        quantity: "quality_ratio",
        paper: 100.0,
        scenario: "5.1-case4-near-gv-r0.1",
        source: "Section 5.1 (4), Fig. 8 top right: \"the cover quality ratio can reach 100% in both cases\"",
    },
    Reported {
        id: "5.1-case4-near-gv-r0.2-quality_ratio",
        section: "5.1",
        case: "case 4, start near the centre, GV, r^u = 0.2",
        quantity: "quality_ratio",
        paper: 100.0,
        scenario: "5.1-case4-near-gv-r0.2",
        source: "Section 5.1 (4), Fig. 8 bottom left",
    },
    Reported {
        id: "5.1-case4-far-gv-r0.1-quality_ratio",
        section: "5.1",
        case: "case 4, start far from the centre, GV, r^u = 0.1",
        quantity: "quality_ratio",
        paper: 100.0,
        scenario: "5.1-case4-far-gv-r0.1",
        source: "Section 5.1 (4), Fig. 9: \"the GV method can achieve good results, and the cover quality ratio can reach 100%\"",
    },
    Reported {
        id: "5.1-case4-far-gv-r0.2-quality_ratio",
        section: "5.1",
        case: "case 4, start far from the centre, GV, r^u = 0.2",
        quantity: "quality_ratio",
        paper: 100.0,
        scenario: "5.1-case4-far-gv-r0.2",
        source: "Section 5.1 (4), Fig. 9",
    },
    Reported {
        id: "5.1-case4-far-voronoi-quality_ratio",
        section: "5.1",
        case: "case 4, start far from the centre, Voronoi (r^u = 0)",
        quantity: "quality_ratio",
        paper: 86.1,
        scenario: "5.1-case4-far-voronoi",
        source: "Section 5.1 (4), Fig. 9 bottom right: \"the cover quality ratio is 86.1%\"",
    },
    Reported {
        id: "5.2-case1-coverage",
        section: "5.2",
        case: "case 1, square 6 m x 6 m",
        quantity: "coverage",
        paper: 91.96,
        scenario: "5.2-case1-square",
        source: "Section 5.2 (1), Fig. 10",
    },
    Reported {
        id: "5.2-case2-coverage",
        section: "5.2",
        case: "case 2, rectangle 8.5 m x 2.8 m",
        quantity: "coverage",
        paper: 94.96,
        scenario: "5.2-case2-rectangle",
        source: "Section 5.2 (2), Fig. 12",
    },
    Reported {
        id: "5.2-case3-coverage",
        section: "5.2",
        case: "case 3, concave region",
        quantity: "coverage",
        paper: 90.31,
        scenario: "5.2-case3-concave",
        source: "Section 5.2 (3), Fig. 14",
    },
];

/// The qualitative claims of Section 5, checked on every run of the section they concern.
pub(crate) const CLAIMS: &[(&str, &str)] = &[
    (
        "H rises monotonically",
        "Section 5.2 (1): \"the swarm coverage quality goal increases monotonously\"",
    ),
    (
        "altitudes stay within [z_min, z_max]",
        "Section 5.2 (4): the UAVs reach the limit z_max = 2.3 m",
    ),
];
