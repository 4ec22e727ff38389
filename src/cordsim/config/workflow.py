"""The configuration checks a workflow run makes as the Snakefile is read
(workflow/rules/common.smk), so that a bad value stops ``snakemake -n`` before the DAG with one
line that names it."""

from __future__ import annotations

from collections.abc import Mapping, MutableMapping, Sequence
from pathlib import Path
from typing import Any

from cordsim.config.rules import check_consistency
from cordsim.config.schema import config_schema
from cordsim.config.validate import (ConfigError, locate, type_command_line_values,
                                     validate_config)

#: the configuration every run starts from (the Snakefile's ``configfile:``)
BASE_CONFIG = "config/config.yaml"


def check_start(config: MutableMapping[str, Any], schema_file: str | Path,
                overlays: Sequence[str | Path], command_line: Mapping[str, Any],
                threads: Mapping[str, Any]) -> None:
    """Stop a run before any job, with one line per offending key (key, value, allowed range),
    then one per broken cross-field rule (sums, orders, references to pellets, cases and meshes;
    :func:`cordsim.config.rules.check_consistency`), each prefixed by the file that sets the key
    (:data:`BASE_CONFIG`, the ``--configfile`` ``overlays`` in order, then ``--config``); and for
    a rule given fewer than one thread (``--set-threads RULE=0`` would reach
    ``numba.set_num_threads`` in the job).

    ``config``: the merged configuration, checked against the schema of ``schema_file``
    completed by the registered laws (:func:`cordsim.config.schema.config_schema`); its nested
    ``--config`` values (``command_line``; Snakemake leaves ``impact={velocity_m_s: 4.2}``'s
    strings) are typed here first;
    ``threads``: rule -> the threads set on the command line (a number, or Snakemake's resource
    object holding it as ``raw``; an expression passes)."""
    type_command_line_values(config, command_line)
    try:
        validate_config(config, config_schema(schema_file))
        check_consistency(config)
    except ConfigError as err:
        raise locate(err, [BASE_CONFIG, *overlays], command_line) from None
    for rule, value in threads.items():
        n = getattr(value, "raw", value)
        if isinstance(n, int) and n < 1:
            raise ConfigError(f"--set-threads {rule}={n}: a rule needs threads >= 1")
