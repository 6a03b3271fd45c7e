"""Campaigns: many simulations of one supervisor under sampled perturbations, on local or Dask workers.

* :mod:`~hybrid.campaign.schema` — the campaign file (:func:`load_campaign`, :class:`Campaign`);
* :mod:`~hybrid.campaign.targets` — what may be perturbed and how a value enters a run;
* :mod:`~hybrid.campaign.sampling` — each run's trajectory, level, values and random stream;
* :mod:`~hybrid.campaign.runner` — one run as a worker executes it, and its row;
* :mod:`~hybrid.campaign.executors` — local processes, a Dask cluster, or this process;
* :mod:`~hybrid.campaign.output` — the rows on disk, and resuming;
* :mod:`~hybrid.campaign.summary` — success rate and its exact interval, percentiles, margins;
* :mod:`~hybrid.campaign.plots` — the sweep figures.

The package never imports :mod:`verify` (the settled level ``L`` of a row's
``max_v_over_l`` is passed in by the caller) nor the command line.
"""

from hybrid.campaign.sampling import RunPlan, run_plan, run_stream
from hybrid.campaign.schema import Campaign, Distribution, load_campaign
from hybrid.campaign.summary import clopper_pearson, summarize

__all__ = ["Campaign", "Distribution", "RunPlan", "load_campaign", "run_plan", "run_stream", "summarize",
           "clopper_pearson"]
