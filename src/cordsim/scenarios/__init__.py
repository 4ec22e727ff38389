"""The paper's validation cases, each built from a mesh and the configuration: indentation
(Fradet et al. 2016, Fig. 6; :mod:`cordsim.scenarios.indentation`, its settings, model and
metrics in ``indentation_settings``, ``indentation_model`` and ``indentation_metrics``) and
pellet impact (Persson 2009, Figs 7-13; :mod:`cordsim.scenarios.impact`, its settings, model and
metrics in ``impact_settings``, ``impact_model`` and ``impact_metrics``), with what both build
the same way (parts, symmetry planes, the support) in :mod:`cordsim.scenarios.common`."""
