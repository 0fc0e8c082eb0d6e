"""The HTTP API: each route parses its request, calls the command's job (through the cache) and replies.

A request answered before is answered again from the cache on the event
loop; any other is validated and computed on a worker thread, so a slow job
never stalls the server.  Every job is called as the CLI calls
it, with the CLI's defaults and never with ``allow_large``: the work bounds
(``jobs.bounds``) hold here as they do on the command line.  A job that makes
files has two routes: ``POST /api/JOB`` answers with the report and the file
list, ``POST /api/JOB/files/{path}`` with one file's bytes.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from fastapi import APIRouter, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import JSONResponse, Response
from pydantic import BaseModel

from .. import jobs
from ..errors import SpecError
from ..formats.strict_json import json_ready
from ..jobs.inputs import Design, design_in_text, overrides, resolve_design
from ..outputs import JobResult
from .cache import VALUES_READ, ResultCache, cache_key
from .fields import api_fields_of, field_table
from .lanes import ClientGone
from .replies import file_reply, job_reply
from .schemas import (
    BuildIn,
    DesignIn,
    DesignTargetIn,
    FoldIn,
    MeshIn,
    MotionIn,
    OpenIn,
    PatternIn,
    PreviewIn,
    Refusal,
    StiffnessIn,
    WorkspaceIn,
)

# matplotlib's pyplot (the force-stroke plots) keeps global state: one plot at a time
PYPLOT = threading.Lock()
ERROR: dict[int | str, dict[str, Any]] = {422: {"model": Refusal, "description": "Refused, with the CLI's words"}}

router = APIRouter(prefix="/api")


def cache(request: Request) -> ResultCache:
    return request.app.state.cache


def design_inputs(body: DesignIn) -> dict[str, Any]:
    """``resolve_design``'s arguments from a request: the preset, the spec fields, the outer/inner tables."""
    layers = {name: getattr(body, name) for name in ("outer", "inner") if getattr(body, name) is not None}
    data = {name: layer.spec_values() for name, layer in layers.items()} if layers else None
    return {"preset": body.preset, "changes": overrides(**body.spec_values()), "spec_data": data}


def request_fields(design: Design) -> dict[str, Any]:
    """A design as a request's fields (a double one as its outer and inner tables)."""
    spec = design.to_dict()
    return {k: api_fields_of(v) for k, v in spec.items()} if "outer" in spec else api_fields_of(spec)


def design_of(body: DesignIn) -> tuple[Design, str]:
    """The validated design and the file stem the CLI would use (the preset's name, else ``rebo``)."""
    return resolve_design(spec_file=None, **design_inputs(body)), body.preset or "rebo"


def run(request: Request, job: str, inputs: dict[str, Any], call: Any) -> JobResult[Any]:
    """The job's result for its validated inputs: from the cache, or computed once (on a worker thread)."""
    return cache(request).get(cache_key(job, inputs), call, keep_values=job in VALUES_READ)


async def answer(request: Request, job: str, body: BaseModel,
                 resolve: Callable[[Any, Request], JobResult[Any]], lane: str = "heavy") -> JobResult[Any]:
    """``resolve(body, request)``: straight from the cache when this exact request was answered before,
    else validated and computed on a worker thread of its lane (``lanes``), so the event loop never waits
    for a job and the page's quick requests never wait behind slow ones."""
    seen = f"{job}@{body.model_dump_json()}"
    result = cache(request).peek(seen)
    if result is None:
        async with request.app.state.lanes[lane].admit():
            if await request.is_disconnected():      # the page moved on while this waited: do not start it
                raise ClientGone()
            result = await run_in_threadpool(resolve, body, request)
        cache(request).put(seen, result)
    return result

def job_routes(job: str, body_type: type[BaseModel], resolve: Callable[[Any, Request], JobResult[Any]], *,
               summary: str, file_summary: str, lane: str | Callable[[Any], str] = "heavy",
               reply: Callable[[JobResult[Any], Any], JSONResponse] | None = None) -> None:
    """``POST /{job}`` (the report: ``reply(result, body)``, by default ``job_reply`` with the body's
    ``inline`` files) and ``POST /{job}/files/{path}`` (one file of the same result): one handler, two
    replies."""
    def lane_of(body: Any) -> str:
        return lane(body) if callable(lane) else lane

    async def report(body: Any, request: Request) -> JSONResponse:
        result = await answer(request, job, body, resolve, lane_of(body))
        return reply(result, body) if reply else job_reply(result, body.inline)

    async def one_file(path: str, body: Any, request: Request) -> Response:
        return file_reply(await answer(request, job, body, resolve, lane_of(body)), path)

    # FastAPI reads the body's model from the annotations (these are not strings: they are made here)
    report.__name__, one_file.__name__ = job, f"{job}_file"
    report.__annotations__ = {"body": body_type, "request": Request, "return": JSONResponse}
    one_file.__annotations__ = {"path": str, "body": body_type, "request": Request, "return": Response}
    router.post(f"/{job}", summary=summary, responses=ERROR)(report)
    router.post(f"/{job}/files/{{path:path}}", summary=file_summary, response_class=Response,
                responses=ERROR)(one_file)



# --------------------------------------------------------------------------- catalogue

@router.get("/fields", summary="The spec fields: names, units, defaults, bounds")
def fields() -> JSONResponse:
    return JSONResponse({"fields": field_table()})


@router.get("/presets", summary="The built-in designs (as `rebo presets --json`) and their fields")
def presets() -> JSONResponse:
    from ..pattern.presets import preset

    rows = jobs.presets().values
    designs = {row["name"]: request_fields(preset(row["name"])) for row in rows if row["status"] == "ok"}
    return JSONResponse({"presets": rows, "designs": json_ready(designs)})


@router.get("/models", summary="The stiffness models a request may name")
def models() -> JSONResponse:
    from ..stiffness.registry import DEFAULT_MODEL, MODELS, get_model

    rows = [{"key": m.key, "summary": m.summary, "live": m.live, **json_ready(get_model(m.key).describe())}
            for m in MODELS]
    return JSONResponse({"default": DEFAULT_MODEL, "models": rows})


@router.post("/open", summary="The design a spec TOML or a rebo_fold FOLD file holds, as request fields",
             responses=ERROR)
async def open_file(body: OpenIn, request: Request) -> JSONResponse:
    design = await run_in_threadpool(design_in_text, body.name, body.text)
    fields = request_fields(design)
    return JSONResponse(json_ready({"name": body.name, "kind": "double" if "outer" in fields else "single",
                                    "design": fields}))


# --------------------------------------------------------------------------- flat pattern

@router.post("/info", summary="Every derived quantity of a design (as `rebo info --json`)", responses=ERROR)
async def info(body: DesignIn, request: Request) -> JSONResponse:
    return job_reply(await answer(request, "info", body, _info, "info"), feasible=True)


def _info(body: DesignIn, request: Request) -> JobResult[Any]:
    design, _ = design_of(body)
    return run(request, "info", {"design": design.to_dict()}, lambda: jobs.info(design))


def _pattern(body: PatternIn, request: Request) -> JobResult[Any]:
    from ..jobs.flat import drawing_options

    design, stem = design_of(body)
    options = drawing_options(kerf=body.kerf_mm, margin=body.margin_mm, perforation=body.perforation_mm,
                              label=body.label, glue_marks=body.glue_marks)
    formats = list(dict.fromkeys(body.formats))
    inputs = {"design": design.to_dict(), "stem": stem, "part": body.part, "formats": formats,
              "profile": body.profile, "options": options.__dict__}
    return run(request, "pattern", inputs, lambda: jobs.pattern(design, part=body.part, formats=formats,
                                                                profile=body.profile, options=options, stem=stem))


job_routes("pattern", PatternIn, _pattern,
           summary="Crease patterns: SVG, DXF, FOLD, PNG (as `rebo pattern`)",
           file_summary="One file of `rebo pattern`", lane="live")


# --------------------------------------------------------------------------- folded

def _fold(body: FoldIn, request: Request) -> JobResult[Any]:
    design, stem = design_of(body)
    formats = list(dict.fromkeys(body.formats))
    inputs = {"design": design.to_dict(), "stem": stem, "part": body.part, "formats": formats,
              "solid": body.solid, "caps": body.caps, "preview": body.preview}
    return run(request, "fold", inputs, lambda: jobs.fold(design, part=body.part, formats=formats, solid=body.solid,
                                                          caps=body.caps, preview=body.preview, stem=stem))


job_routes("fold", FoldIn, _fold,
           summary="Folded meshes, solids, FOLD, previews and measurements (as `rebo fold`)",
           file_summary="One file of `rebo fold`")


@router.post("/fold/mesh", summary="The folded rest state as arrays for a 3D view (mm, z = tube axis)",
             responses=ERROR)
async def fold_mesh(body: MeshIn, request: Request) -> JSONResponse:
    from ..choices import FoldFormat

    # the same job as `rebo fold --format glb --no-solid --no-preview`, so its GLB download is this mesh
    fold_body = FoldIn(**body.model_dump(), formats=[FoldFormat.GLB], solid=False, preview=False)
    result = await answer(request, "fold", fold_body, _fold, "live")
    layers = []
    for layer in result.values.folded.layers:
        kind, _ = layer.face_kinds()
        layers.append({"part": layer.part, "vertices_mm": layer.coords3d.round(4),
                       "triangles": layer.triangles, "triangle_kind": kind[layer.triangle_face]})
    return JSONResponse(json_ready({"units": "mm", "frame": result.extra.get("frame"),
                                    "measurements": result.report["measurements"], "layers": layers,
                                    "warnings": list(result.warnings)}))


def _motion(body: MotionIn, request: Request) -> JobResult[Any]:
    design, stem = design_of(body)
    inputs = {"design": design.to_dict(), "model": body.model, "stroke": body.stroke_mm,
              "curve_points": body.curve_points, "stem": stem}
    return run(request, "motion", inputs, lambda: jobs.motion(design, model=_model(body.model, None),
                                                              stroke=body.stroke_mm, curve_points=body.curve_points,
                                                              stem=stem))


job_routes("motion", MotionIn, _motion,
           summary=("The spring compressing: shapes per mm of stroke (physics model's linear field), "
                    "energy density per face, force along a model's curve; with stroke_mm a GLB of that state"),
           file_summary="The GLB of `motion` at stroke_mm (what the 3D view shows)",
           reply=lambda result, body: job_reply(result))


def _preview(body: PreviewIn, request: Request) -> JobResult[Any]:
    design, stem = design_of(body)
    views = list(dict.fromkeys(body.views))
    inputs = {"design": design.to_dict(), "stem": stem, "part": body.part, "views": views}
    return run(request, "preview", inputs, lambda: jobs.preview(design, part=body.part, views=views, stem=stem))


job_routes("preview", PreviewIn, _preview,
           summary="A PNG of the folded rest state (as `rebo preview`)",
           file_summary="The PNG of `rebo preview`", lane="live",
           reply=lambda result, body: job_reply(result))


# --------------------------------------------------------------------------- stiffness

def _model(key: str, calibration: Any, sheet: str | dict[str, Any] | None = None) -> Any:
    from ..stiffness.registry import get_model

    if sheet is not None:        # a preset's name or a table: never a path (this is a server, not a shell)
        from ..jobs.inputs import stiffness_model
        from ..stiffness.physics.sheets.presets import sheet_preset
        from ..stiffness.physics.sheets.sheet import Sheet

        if key != "physics":
            raise SpecError("sheet", "applies to the physics model only", "model = physics")
        if calibration is not None:
            raise SpecError("calibration", "fits the law to measured points; the physics model takes a sheet",
                            "leave calibration out")
        return stiffness_model("physics", sheet=sheet_preset(sheet) if isinstance(sheet, str)
                               else Sheet.from_mapping(sheet))
    if calibration is None:
        return get_model(key)
    from ..stiffness.calibration import fit_calibration

    return fit_calibration(calibration.points, geometry=calibration.geometry, material=calibration.material,
                           name=calibration.name)


def _stiffness(body: StiffnessIn, request: Request) -> JobResult[Any]:
    design, _ = design_of(body)
    model = _model(body.model, body.calibration, body.sheet)
    inputs = {"design": design.to_dict(), "model": body.model,
              "calibration": body.calibration.model_dump() if body.calibration else None,
              "springs": body.springs, "stacked": body.stacked, "hookean": body.hookean_fraction, "plot": body.plot,
              "protocol": body.protocol, "path_level": body.path_level, "cycle": body.cycle,
              "mount": body.mount_N_per_m, "sheet": body.sheet}
    options: dict[str, Any] = dict(springs=body.springs, stacked=body.stacked, hookean_fraction=body.hookean_fraction,
                                   protocol=body.protocol, path_level=body.path_level, cycle=body.cycle,
                                   mount=body.mount_N_per_m)

    def call() -> JobResult[Any]:
        if not body.plot:
            return jobs.stiffness(design, model=model, **options)
        with PYPLOT:
            return jobs.stiffness(design, model=model, plot=True, **options)

    return run(request, "stiffness", inputs, call)


def stiffness_lane(body: StiffnessIn) -> str:
    """The closed-form models answer in milliseconds; the physics model solves a shell (seconds)."""
    return "heavy" if body.model == "physics" else "live"


def _stiffness_reply(result: JobResult[Any], body: StiffnessIn) -> JSONResponse:
    stroke, force = result.values.curve.sample(body.curve_points)
    return job_reply(result, curve_samples={"stroke_mm": stroke, "force_N": force})


job_routes("stiffness", StiffnessIn, _stiffness,
           summary="Predicted stiffness and force-stroke curve (as `rebo stiffness --json`)",
           file_summary="The force-stroke plot (with plot = true)",
           lane=stiffness_lane, reply=_stiffness_reply)


def _design(body: DesignTargetIn, request: Request) -> JobResult[Any]:
    from ..stiffness.registry import get_model

    model = get_model(body.model)
    options: dict[str, Any] = {
        "kind": body.kind, "max_cone_angle": body.max_cone_angle_deg, "max_diameter": body.max_diameter_mm,
        "stroke": body.stroke_mm, "layers": body.n_layers, "layer_height": body.layer_height_mm,
        "thickness": body.thickness_mm, "theta_rule": body.theta_rule, "tolerance_percent": body.tolerance_percent,
        "grid_step": body.grid_step_deg, "top": body.top, "pick": body.pick, "patterns": body.patterns}
    inputs = {"target": body.stiffness_N_per_m, "model": body.model, **options}
    # a request is one job on the server's pool: no Dask cluster of its own
    return run(request, "design", inputs,
               lambda: jobs.design(body.stiffness_N_per_m, model=model, parallel=False, **options))


job_routes("design", DesignTargetIn, _design,
           summary="Springs for a target stiffness, ranked (as `rebo design --json`)",
           file_summary="A pattern file of the picked design (with patterns = true)")


# --------------------------------------------------------------------------- fabrication

def _build(body: BuildIn, request: Request) -> JobResult[Any]:
    from ..jobs.fabricate import project_from

    perforate = None if body.perforation_mm is None else "{!r}/{!r}".format(*body.perforation_mm)
    project = project_from(None, count=body.count, bed=body.bed, profile=body.profile, kerf=body.kerf_mm,
                           perforate=perforate, margin=body.margin_mm, gap=body.gap_mm, paper=body.paper,
                           overlap=body.overlap_mm, formats=None if body.formats is None else ",".join(body.formats),
                           zip=body.zip, **design_inputs(body))
    inputs = {"project": repr(project)}           # a frozen dataclass: its repr is every value it holds
    return run(request, "build", inputs, lambda: jobs.build(project))


job_routes("build", BuildIn, _build,
           summary="Every part nested on the cutter's sheets (as `rebo build`; zip on by default)",
           file_summary="One file of `rebo build`, e.g. the zip bundle")


# --------------------------------------------------------------------------- juggler

def _workspace(body: WorkspaceIn, request: Request) -> JobResult[Any]:
    from ..jobs.juggler import juggler_params

    params = juggler_params(body.d_mm, body.l_max_mm, body.l_min_mm, body.pulley_radius_mm, body.stiffness_N_per_m,
                            body.torque_limit_N_m)
    inputs = {"params": params.as_dict(), "order": body.order, "mesh_resolution": body.mesh_resolution,
              "files": body.files}
    return run(request, "workspace", inputs, lambda: jobs.workspace(params, order=body.order,
                                                                    mesh_resolution=body.mesh_resolution,
                                                                    bundle=body.files))


job_routes("workspace", WorkspaceIn, _workspace,
           summary="The juggler's workspace (as `rebo workspace --json`)",
           file_summary="One file of `rebo workspace --out` (with files = true)")


@router.get("/cache", summary="Entries, bytes, hits and misses of the result cache")
def cache_stats(request: Request) -> JSONResponse:
    return JSONResponse(cache(request).stats())


@router.get("/queue", summary="Each lane's slots, queue, running and waiting jobs (``lanes``)")
def queue_stats(request: Request) -> JSONResponse:
    return JSONResponse({name: lane.stats() for name, lane in request.app.state.lanes.items()})
