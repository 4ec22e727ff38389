"""What each figure of the study shows, beside what the paper says its figure shows.

One :class:`Caption` per figure stem, in the paper's order (Figs 1-13), then the project's own
figures. The report (:mod:`cordsim.reporting.report`) lays the figures out in this order with these
captions. ``paper`` quotes the paper's caption where it prints one; for the figures it prints
none (Figs 2, 6-10 in the text the project works from) it says what the paper's text says the
figure shows, and says so.
"""

from __future__ import annotations

from dataclasses import dataclass

#: the prefix of a ``paper`` text that is not the paper's caption
NO_CAPTION = "No caption in the paper's text, which says the figure shows: "


@dataclass(frozen=True)
class Caption:
    """A figure's title (``Fig. 4``), what our figure shows, and the paper's caption."""

    title: str
    ours: str
    paper: str


FIGURES: dict[str, Caption] = {
    "fig1": Caption(
        "Fig. 1",
        "The indentation model as built: the quarter (or full) cord-pia mesh mirrored to the "
        "whole specimen, the rigid posterior support and the cylindrical indenter, isometric; "
        "and the mid-span cross-section with the cord and pia dimensions.",
        "(A) Indentation test simulation setup, isometric view. (B) Transverse cross-sectional "
        "view of the spinal cord-pia mater complex with the dimensions used in the indentation "
        "simulations."),
    "fig2": Caption(
        "Fig. 2",
        "The impact model as built: (A) the specimen mesh on its rigid support with pellet I "
        "above mid-span, isometric; (B) the transverse cross-section with its dimensions; "
        "(C) the pellets' faces with their areas and diameters.",
        NO_CAPTION + "(A) the three-dimensional model of the cord and pia mater, the rigid "
        "support wall and the three pellets; (B) the pellets, face areas 314 (I), 157 (II) and "
        "78.5 mm^2 (III)."),
    "fig3": Caption(
        "Fig. 3",
        "Pellet I trajectories (displacement vs time from first contact) split into 1) loading, "
        "2) rebound and 3) unloading (lines, a cubic, lines) and the pointwise average of the "
        "fitted trials over the same window as the phases, to the mean end of the unloading; "
        "virtual trials (model runs at the paper's min / average / max speeds) where no "
        "digitised trials are bundled.",
        "Experimental trajectories including the average response for all impacts of Pellet I "
        "on the spinal Cord-pia mater complex divided into three regions: 1) loading, "
        "2) rebound, and 3) unloading (Persson 2009)."),
    "fig4": Caption(
        "Fig. 4",
        "The cord's hyper-viscoelastic Ogden model (Table 1 and our fit) in single-element "
        "unconfined compression at the four strain rates, against the curves it was fitted to "
        "(virtual curves generated from Table 1 when none are bundled).",
        "Optimized response of the hyper-viscoelastic Ogden material model in single element "
        "test cases compared to unconfined compression test data of the spinal cord tissue "
        "(Jannesar et al., 2018)."),
    "fig5": Caption(
        "Fig. 5",
        "The pia's one-term Ogden model (Table 1 and our fit) in a single-element tension test, "
        "against the curves it was fitted to (virtual when none are bundled).",
        "Optimized response of the hyperelastic Ogden material model in a single element test "
        "case compared to tensile test data of the pia mater (Jin et al., 2006). Other "
        "strain-stress curves with different Young's modulus reported in studies were "
        "presented."),
    "fig6": Caption(
        "Fig. 6",
        "Indenter force vs transverse compression at 0.5, 5 and 50 /s, the model's QLV readings "
        "(and the experimental corridors where digitised curves are bundled).",
        NO_CAPTION + "the force on the cylinder vs transverse compression at the three "
        "experimental rates (0.5, 5 and 50 /s), the model within one standard deviation of the "
        "experiments up to 60% compression."),
    "fig7": Caption(
        "Fig. 7",
        "Pellet displacement vs time from first contact for pellets I-III, with the loading, "
        "rebound and unloading phases the paper's method finds (and the trials where bundled).",
        NO_CAPTION + "the pellets' kinematics, model vs experiment: matched in the loading and "
        "rebound phases up to the maximum deformation, the model's unloading faster."),
    "fig8": Caption(
        "Fig. 8",
        "Maximum deformation of the cord-pia complex for pellets I-III: the model's bar beside "
        "the experimental mean with the trials' range (drawn when digitised trials are bundled; "
        "the figure says so when none are), with the paper's reported difference.",
        NO_CAPTION + "the maximum deformation for the three pellets within the experimental "
        "range: pellets I and II slightly above the experimental average, pellet III just above "
        "its lower bound."),
    "fig9": Caption(
        "Fig. 9",
        "Durations of the loading, rebound and unloading phases per pellet, the model's beside "
        "the mean of the digitised trials where bundled, the unloading to where its fitted line "
        "returns to the contact displacement; with the mean unloading durations the paper's "
        "60% (5.2 ms) shortfall implies (experiment ~8.7 ms, model ~3.5 ms).",
        NO_CAPTION + "the unloading phase, which in the model ends sooner than in the "
        "experiments (shorter by 60%, 5.2 ms, on average)."),
    "fig10": Caption(
        "Fig. 10",
        "The pia study: (a) maximum transverse compression vs pia thickness, the linear "
        "elastic pia marked; (b) maximum deformation per pia variant (with the experimental "
        "mean where trials are bundled); (c) the pia strain distribution in the impact zone.",
        NO_CAPTION + "maximum compression within 1% over the four pia thicknesses; a linear "
        "elastic pia 38.5% below the experimental mean deformation; the pia reducing the "
        "maximum compression by 9% on average."),
    "fig11": Caption(
        "Fig. 11",
        "Pellet trajectories at the minimum, average and maximum velocity of each pellet's "
        "trials (the paper's velocity table), per pellet.",
        "Spinal cord impact model velocity sensitivity study. Values of minimum, maximum and "
        "average velocities were calculated from based on initial slope of the experimental "
        "data (pellet trajectories)."),
    "fig12": Caption(
        "Fig. 12",
        "Cord volume fraction at or above each maximum mean strain rate over the contact, per "
        "pellet; 77.22 /s (the highest rate the material was fitted at) marked.",
        "Volume fraction of the spinal cord that was subjected to maximum mean strain rate."),
    "fig13": Caption(
        "Fig. 13",
        "Pia volume fraction in the impact zone at or above each maximum principal strain over "
        "the contact, per pellet, with the failure strains the paper cites (20%; 28-48%).",
        "Volume fraction of the pia mater that was subjected to maximum principal strain in "
        "the impact model in the vicinity of the impact."),
    "gap_blind": Caption(
        "Project figure: gap diagnosis",
        "The gap diagnosis's blind suite: how well it recovers hidden causes from virtual "
        "impact experiments (virtual data only).",
        "Not in the paper."),
}
