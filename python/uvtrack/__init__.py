"""uvtrack: trajectory-tracking control of underwater vehicles (docs/python.md).

The compiled part (_uvtrack) binds the C++ scenario and campaign layers; read_campaign reads a
campaign's SQLite database with Python's own sqlite3 into numpy arrays and dicts (no pandas).
"""
import math
import os
import sqlite3

import numpy as np

from ._uvtrack import Error, Run, Scenario, __version__, run_campaign

__all__ = ["Error", "Run", "Scenario", "__version__", "run_campaign", "read_campaign"]

_RUN_NUMBERS = ["run_index", "scenario_index", "point", "grid_index", "sample_index", "seed", "t_end", "steps", "wall_s"]
_RUN_TEXT = ["controller", "controller_type", "status", "reason"]


def read_campaign(out_dir):
    """Every stored run of the campaign in out_dir (its campaign.sqlite, docs/campaigns.md), ordered
    by run index, as plain Python and numpy:

      campaign    dict: name, campaign_file, uvtrack_version, total_runs, started_at, ended_at
      scenarios   list of dicts: file, name, vehicle (by scenario_index)
      parameters  list of the varied key paths, in the campaign file's order
      runs        dict: numpy arrays for run_index, scenario_index, point, grid_index, sample_index,
                  seed, steps (int64; -1 where the database has none), t_end, wall_s
                  (float64; NaN where none); lists of str for controller, controller_type, status,
                  reason
      values      float64 array (runs x parameters): each run's varied values
      metrics     dict: metric name -> float64 array over the runs (NaN where a run has none)
      units       dict: metric name -> unit

    Raises uvtrack.Error when out_dir has no campaign database. The database is opened read-only
    (nothing is written to it).
    """
    path = os.path.join(os.fspath(out_dir), "campaign.sqlite")
    if not os.path.isfile(path):
        raise Error("%s: no campaign database (run `uvtrack campaign FILE --out %s` or uvtrack.run_campaign first)"
                    % (path, os.fspath(out_dir)))
    con = sqlite3.connect("file:%s?mode=ro" % path, uri=True)
    try:
        row = con.execute("SELECT name, campaign_file, uvtrack_version, total_runs, started_at, ended_at "
                          "FROM campaign WHERE id = 1").fetchone()
        if row is None:
            raise Error("%s: the database has no campaign" % path)
        campaign = dict(zip(["name", "campaign_file", "uvtrack_version", "total_runs", "started_at", "ended_at"], row))
        scenarios = [dict(zip(["file", "name", "vehicle"], r)) for r in con.execute(
            "SELECT file, name, vehicle FROM scenarios WHERE campaign_id = 1 ORDER BY scenario_index")]
        parameters = [r[0] for r in con.execute(
            "SELECT path FROM parameters WHERE campaign_id = 1 ORDER BY position")]
        rows = con.execute("SELECT %s FROM runs WHERE campaign_id = 1 ORDER BY run_index"
                           % ", ".join(_RUN_NUMBERS + _RUN_TEXT)).fetchall()
        runs = {}
        for k, name in enumerate(_RUN_NUMBERS):
            if name in ("t_end", "wall_s"):
                runs[name] = np.array([math.nan if r[k] is None else r[k] for r in rows], dtype=np.float64)
            else:
                runs[name] = np.array([-1 if r[k] is None else r[k] for r in rows], dtype=np.int64)
        for k, name in enumerate(_RUN_TEXT):
            runs[name] = [r[len(_RUN_NUMBERS) + k] or "" for r in rows]
        position = {int(i): k for k, i in enumerate(runs["run_index"])}
        values = np.full((len(rows), len(parameters)), math.nan)
        for run_index, pos, value in con.execute(
                "SELECT run_index, position, value FROM run_values WHERE campaign_id = 1"):
            if run_index in position:
                values[position[run_index], pos] = value
        metrics = {}
        for run_index, name, value in con.execute(
                "SELECT run_index, name, value FROM metrics WHERE campaign_id = 1"):
            if run_index not in position:
                continue
            column = metrics.setdefault(name, np.full(len(rows), math.nan))
            column[position[run_index]] = math.nan if value is None else value
        units = {name: unit for name, unit in con.execute("SELECT name, unit FROM metric_info")}
    finally:
        con.close()
    return {"campaign": campaign, "scenarios": scenarios, "parameters": parameters, "runs": runs,
            "values": values, "metrics": metrics, "units": {k: units.get(k, "") for k in metrics}}
