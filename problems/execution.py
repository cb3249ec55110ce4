"""Where a study's points run: the `executor:` setting, the executor it gives, and a plan
of points run on it with the study's checkpoint."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import AfterValidator, Field, model_validator

from flapopt.limits import check_workers
from flapopt.optimize.executors import scheduler_address
from flapopt.schema import FieldError, StrictModel


class ExecutorSetting(StrictModel):
    """`serial` (this process), or `dask`: a local cluster of `workers` processes started
    for the run (at most 4 per CPU, and never more than there are tasks), or the cluster
    at `scheduler` (an address such as tcp://10.0.0.5:8786, e.g. one started by
    dask-jobqueue, which must answer within a few seconds). `chunk_size`: points per
    task, each task continuing along its points (default: a grid line; 16 samples)."""

    kind: Literal["serial", "dask"] = "serial"
    """Where the points run: `serial`, in this process, or `dask`, on a local cluster of `workers`
    or the cluster at `scheduler`."""
    workers: Annotated[int, Field(ge=1, strict=True), AfterValidator(check_workers)] = 2
    scheduler: Annotated[str, AfterValidator(scheduler_address)] | None = None
    chunk_size: Annotated[int, Field(ge=1, le=100_000)] | None = None

    @model_validator(mode="after")
    def _fields_of_the_kind(self) -> ExecutorSetting:
        given = self.model_fields_set
        if self.kind == "serial":
            for name in ("workers", "scheduler"):
                if name in given:
                    raise FieldError(name, "belongs to kind: dask; a serial executor runs "
                                     "every point in this process")
        elif "workers" in given and self.scheduler is not None:
            raise FieldError("workers", "a cluster at `scheduler` has its own workers; give "
                             "`workers` (a local cluster) or `scheduler`, not both")
        return self


def executor_of(setting: ExecutorSetting, execution):
    """The executor of a study's setting, `--workers` overriding it; a scheduler that
    does not answer is refused here, before anything is computed or written."""
    from flapopt.optimize.executors import DaskExecutor, SerialExecutor

    if execution.workers is not None:
        return SerialExecutor() if execution.workers == 1 else DaskExecutor(
            execution.workers, field="--workers")
    if setting.kind == "serial":
        return SerialExecutor()
    executor = DaskExecutor(setting.workers, setting.scheduler)
    executor.reach()
    return executor


def plan_key(study) -> str:
    """The hash that names a study's points (in a checkpoint, in each process's cache):
    its resolved config without where the points run, which does not change them."""
    from flapopt.results import config_hash

    resolved = study.resolved()     # where the points run does not change them: not hashed
    resolved.pop("inputs", None)    # nor a file's bytes (a comment): its content is there
    if "executor" in resolved["settings"]:
        resolved["settings"]["executor"] = {
            "chunk_size": resolved["settings"]["executor"].get("chunk_size")}
    return config_hash(resolved)


def run_plan(study, plan, builder: str, executor, desc: str):
    """Run a plan of a study's points on its executor with its checkpoint (resumed when
    asked); (records in plan order, how many were resumed)."""
    from flapopt.checkpoints import open_checkpoint
    from flapopt.console import say
    from flapopt.optimize.executors import PointContext, execute

    module, function = builder.rsplit(".", 1)
    context = PointContext(module, function, study, plan_key(study))
    checkpoint = None
    if study.execution.checkpoint is not None:
        checkpoint, message = open_checkpoint(study.execution.checkpoint,
                                              context.key, study.execution.resume,
                                              len(plan))
        if message:
            say(message)
    try:
        return execute(plan, context, executor, checkpoint, study.execution.retry_failed,
                       desc)
    finally:
        if checkpoint is not None:
            checkpoint.close()
