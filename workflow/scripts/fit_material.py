"""Fit the cord (Ogden + QLV) or pia (Ogden) to its curves; write the fit and its model curves."""

from pathlib import Path

import numba
import numpy as np

from cordsim.fitting import fit as fitting
from cordsim.data.experimental import read_curve
from cordsim.io import script_logging, write_json, write_netcdf
from cordsim.units import si_mapping, to_si

log = script_logging(snakemake.log[0])
root = Path(snakemake.input.schema).parents[1]  # data/experimental
numba.set_num_threads(snakemake.threads)
p = snakemake.params
cfg = p.fitting
curves = [fitting.Curve.from_frame(read_curve(path, p.kind, root), Path(path).name)
          for path in snakemake.input.curves]
response = fitting.get_response(cfg["forward_model"])
common = dict(bounds=si_mapping(cfg["bounds"]), response=response, n_steps=cfg["n_steps"],
              max_nfev=cfg["max_nfev"])
if p.part == "cord":
    c = cfg["cord"]
    result = fitting.fit_cord(curves, p.spec, initial_g=c["initial_G"],
                              initial_beta_per_s=to_si("beta_per_s", c["initial_beta_per_s"]),
                              initial_alpha=c["initial_alpha"], **common)
else:
    result = fitting.fit_pia(curves, p.spec, initial_alpha=cfg["pia"]["initial_alpha"], **common)
log.info("%s fit: %s (%s, %d evaluations)", p.part, result.params, result.message, result.nfev)
for metrics in result.curves:
    log.info("  %s", metrics)
extreme = max((c.strain for c in curves), key=lambda s: np.max(np.abs(s)))
final = float(extreme[np.argmax(np.abs(extreme))])
model = fitting.rate_sweep(response, result.spec, sorted({c.strain_rate for c in curves}), final,
                           cfg["n_steps"])
model.attrs.update(part=p.part, forward_model=cfg["forward_model"], fitted=result.params,
                   data_source=sorted({c.source for c in curves}), source_hash=p.source_hash)
write_json(result.to_dict(), snakemake.output.fit)
write_netcdf(model, snakemake.output.model,
             source="virtual" if model.attrs["data_source"] == ["virtual"] else "simulated")
