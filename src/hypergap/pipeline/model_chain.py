"""The run's flight-model chain from a full model: database, surrogate, nu-gap refinement.

``hypergap run`` (:mod:`hypergap.pipeline.run`) builds its flight model as: the surrogate stage
(database, IFFD screening, polynomial fits; paper section 2.3), the ascent plan on that
surrogate, the ascent-start controller, then the surrogate-fidelity stage (issue #16: the
nu-gap to the full model along the ascent, with database refinement), whose refined surrogate,
when it has one, replaces the fitted one for every later stage.  :func:`surrogate_chain` is that
sequence as one function, for callers that need the run's own model of another vehicle
(``hypergap study`` with ``surrogate = true``, docs/study.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from hypergap.config import RunConfig
from hypergap.dynamics import FlightModel
from hypergap.model import FullModel
from hypergap.pipeline import ascent_robustness, stages
from hypergap.pipeline.ascent_results import FidelityResult
from hypergap.pipeline.runner import Runner
from hypergap.pipeline.surrogate_stage import SurrogateStage, run_surrogate_stage
from hypergap.surrogate.modelfile import ModelFile
from hypergap.validation import StageFailure

__all__ = ["ModelChain", "surrogate_chain"]


@dataclass(frozen=True)
class ModelChain:
    """The flight model a run uses and how it was obtained.

    Attributes
    ----------
    model : FlightModel
        The refined surrogate when the fidelity stage refined it, else the fitted one.
    model_file : ModelFile
        Its model file.
    key : str
        Stage-cache key of the model (the upstream of the later stages).
    surrogate : SurrogateStage
        The surrogate stage's result (fits, Table 1 analogue, held-out data).
    fidelity : FidelityResult or None
        The surrogate-fidelity stage's result; ``None`` when it did not run or failed.
    fidelity_error : StageFailure or None
        Why the fidelity stage (or the ascent-start controller it needs) could not complete;
        ``None`` when it completed or was not attempted because the ascent plan failed.
    fidelity_failure : str
        Why the fitted surrogate was kept ('' when the fidelity stage completed).
    """

    model: FlightModel
    model_file: ModelFile
    key: str
    surrogate: SurrogateStage
    fidelity: FidelityResult | None
    fidelity_error: StageFailure | None
    fidelity_failure: str

    @property
    def refined(self) -> bool:
        """The fidelity stage's refined surrogate replaced the fitted one."""
        return self.fidelity is not None and self.fidelity.refined_model is not None


def surrogate_chain(runner: Runner, cfg: RunConfig, full: FullModel, cache: Path
                    ) -> ModelChain:
    """Surrogate of ``full`` with ``cfg``'s settings, refined in the nu-gap as the run does.

    Parameters
    ----------
    runner : Runner
        Stage runner (its store caches the stages).
    cfg : RunConfig
        Run configuration; its ``vehicle_text`` must be the text ``full`` was built from (it
        keys the database cache).
    full : FullModel
    cache : Path
        Stage-cache folder (databases under ``cache / "database"``).

    Raises
    ------
    StageFailure
        The surrogate stage could not complete.  A failing ascent plan or fidelity stage leaves
        the fitted surrogate (as in ``hypergap run``), with the reason in ``fidelity_failure``.
    """
    key, sur = run_surrogate_stage(runner, cfg, full, cache)
    model_file = sur.model_file
    model = FlightModel.from_model_file(model_file, earth=cfg.run.earth)
    try:
        plan0 = stages.make_plan(model, cfg)
    except StageFailure as exc:  # the run's "ascent plan" stage fails the same way later
        return ModelChain(model, model_file, key, sur, None, None, f"ascent plan: {exc}")
    try:
        design0 = stages.design_controller(
            model, cfg, "ascent start", float(plan0.velocity[0]), float(plan0.altitude[0]),
            guess=(plan0.alpha[0], plan0.delta_e[0], plan0.phi[0]))
        fkey, fid = ascent_robustness.fidelity_stage(runner, cfg, full, model, plan0, design0,
                                                     cache, key)
    except StageFailure as exc:
        return ModelChain(model, model_file, key, sur, None, exc, str(exc))
    if fid.refined_model is None:
        return ModelChain(model, model_file, key, sur, fid, None, "")
    model_file = fid.refined_model
    return ModelChain(FlightModel.from_model_file(model_file, earth=cfg.run.earth), model_file,
                      fkey, sur, fid, None, "")
