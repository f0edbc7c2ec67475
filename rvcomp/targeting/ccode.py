"""The correction model as dependency-free C: CasADi's code generation plus a checked entry point.

:func:`write_correction_c_code` writes one ``.c`` and one ``.h``. The ``.c``
holds CasADi's generated code of the model (plain C89 arithmetic and
``<math.h>``, no allocation: the model is an SX Function, whose work vectors
CasADi sizes at generation time as the header's ``*_SZ_*`` macros) followed
by the hand-written entry point::

    int rvcomp_correction(const double *in, double *out);

``in`` holds the grid's fields in grid order (SI); ``out`` the corrections and
the aim offset (SI). It returns 0, or the 1-based index of the first input
outside the validated domain (a NaN is outside), or -1 if the generated
function fails; ``out`` is written only on success. The work arrays are
static, so the function is not reentrant across threads. The header documents
the inputs, outputs, domain and the validated error.
"""

from __future__ import annotations

import pathlib
import tempfile

from ..errors import CaseError

__all__ = ["ENTRY_POINT", "write_correction_c_code", "output_unit"]

#: The C entry point's name.
ENTRY_POINT = "rvcomp_correction"


def output_unit(name: str) -> str:
    """The SI unit of a model output (``delta_speed`` m/s, other ``delta_*`` rad, else m).

    Parameters
    ----------
    name : str
        An output of :func:`~rvcomp.targeting.correction_model.correction_model`.

    Returns
    -------
    str
    """
    if name == "delta_speed":
        return "m/s"
    return "rad" if name.startswith("delta_") else "m"


def _field_unit(field: str) -> str:
    from ..case.fields import STUDY_FIELDS
    from ..units import KINDS

    return KINDS[STUDY_FIELDS[field]][0] or "1"


def _header_comment(model, domain: dict, validation, stem: str) -> str:
    lines = [f"{stem}.h: the rvcomp targeting correction model, as generated C.", "",
             f"  int {ENTRY_POINT}(const double *in, double *out);", "",
             "Returns 0 on success; k > 0 when input k (1-based) is outside the domain below",
             "(or NaN); -1 if the generated function fails. out is written only on success.",
             "No CasADi, Python or heap allocation at run time; static work arrays (not",
             "reentrant across threads).", "", "Inputs, in this order (SI), and the domain:"]
    for i, (field, (low, high)) in enumerate(domain.items()):
        lines.append(f"  in[{i}]  {field}  [{_field_unit(field)}]  in [{low:.17g}, {high:.17g}]")
    lines += ["", "Outputs, in this order (SI):"]
    for i in range(model.n_out()):
        name = model.name_out(i)
        lines.append(f"  out[{i}] {name}  [{output_unit(name)}]")
    lines += ["", "delta_*: change of the entry variable (on wgs84 the heading is the azimuth);",
              "aim_offset_*: where the corrected entry would land without misalignment,",
              "minus the target (downrange, crossrange) [m]."]
    if validation is not None:
        lines += ["", f"Validated error: at {validation.samples} random points of the domain, "
                  "the residual miss",
                  "of the corrected misaligned trajectory (re-simulated) was at most "
                  f"{validation.max_residual_m:.3g} m",
                  f"(RMS {validation.rms_residual_m:.3g} m, 95th percentile "
                  f"{validation.p95_residual_m:.3g} m), at most "
                  f"{100 * validation.max_fraction_of_uncompensated:.3g} % of the uncompensated "
                  "miss."]
    return "/*\n" + "\n".join(f" * {line}".rstrip() for line in lines) + "\n */\n"


def _wrapper(model, domain: dict, stem: str) -> str:
    name = model.name()
    lows = ", ".join(f"{low:.17g}" for low, _ in domain.values())
    highs = ", ".join(f"{high:.17g}" for _, high in domain.values())
    n_in, n_out = model.n_in(), model.n_out()
    return f"""
/* ---- rvcomp: the checked entry point (hand-written) ---- */
#include "{stem}.h"

#define RVCOMP_SIZE(n) ((n) > 0 ? (n) : 1)

static const double rvcomp_domain_low[{n_in}] = {{{lows}}};
static const double rvcomp_domain_high[{n_in}] = {{{highs}}};
static casadi_int rvcomp_iw[RVCOMP_SIZE({name}_SZ_IW)];
static casadi_real rvcomp_w[RVCOMP_SIZE({name}_SZ_W)];

int {ENTRY_POINT}(const double *in, double *out)
{{
    const casadi_real *arg[RVCOMP_SIZE({name}_SZ_ARG)];
    casadi_real *res[RVCOMP_SIZE({name}_SZ_RES)];
    casadi_real result[{n_out}];
    int i;
    for (i = 0; i < {n_in}; ++i) {{
        /* Written so that a NaN is outside too. */
        if (!(in[i] >= rvcomp_domain_low[i] && in[i] <= rvcomp_domain_high[i])) return i + 1;
    }}
    for (i = 0; i < RVCOMP_SIZE({name}_SZ_ARG); ++i) arg[i] = 0;
    for (i = 0; i < RVCOMP_SIZE({name}_SZ_RES); ++i) res[i] = 0;
    for (i = 0; i < {n_in}; ++i) arg[i] = in + i;
    for (i = 0; i < {n_out}; ++i) res[i] = result + i;
    if ({name}(arg, res, rvcomp_iw, rvcomp_w, 0) != 0) return -1;
    for (i = 0; i < {n_out}; ++i) out[i] = result[i];
    return 0;
}}
"""


def write_correction_c_code(model, path, domain: dict, validation=None) -> tuple:
    """Write the correction model as ``<path>.c`` and ``<path>.h`` (C89, no allocation).

    Parameters
    ----------
    model : casadi.Function
        :func:`~rvcomp.targeting.correction_model.correction_model`: scalar
        inputs (the grid's fields) and scalar outputs.
    path : str or os.PathLike
        The ``.c`` file; the header is written beside it with the suffix ``.h``.
    domain : dict
        Field -> (low, high) [SI], in the model's input order
        (:func:`~rvcomp.targeting.tables.grid_domain`).
    validation : ModelValidation, optional
        Its error is documented in the header.

    Returns
    -------
    (pathlib.Path, pathlib.Path)
        The ``.c`` and ``.h`` written.

    Raises
    ------
    CaseError
        A path that does not end in ``.c``, or a domain that does not match
        the model's inputs.
    """
    import casadi as ca

    from ..io import atomic_write

    source = pathlib.Path(path)
    if source.suffix != ".c":
        raise CaseError("--c-code", str(path), "must name a .c file (the .h is written beside it)")
    if len(domain) != model.n_in():
        raise CaseError("domain", list(domain), f"must give the {model.n_in()} inputs of the model")
    stem = source.stem
    if not stem.isidentifier():
        raise CaseError("--c-code", str(path), "the file's name (without .c) must be a C "
                        "identifier: letters, digits and underscores")
    options = {"with_header": True, "casadi_real": "double", "casadi_int": "int",
               "main": False, "mex": False, "verbose": False}
    with tempfile.TemporaryDirectory() as folder:
        generator = ca.CodeGenerator(f"{stem}.c", options)
        generator.add(model)
        generator.generate(folder + "/")
        generated_c = (pathlib.Path(folder) / f"{stem}.c").read_text()
        generated_h = (pathlib.Path(folder) / f"{stem}.h").read_text()
    guard = f"RVCOMP_{stem.upper()}_H"
    header = (_header_comment(model, domain, validation, stem)
              + f"#ifndef {guard}\n#define {guard}\n\n" + generated_h
              + f"\n#define RVCOMP_CORRECTION_N_IN {model.n_in()}\n"
              f"#define RVCOMP_CORRECTION_N_OUT {model.n_out()}\n\n"
              f"#ifdef __cplusplus\nextern \"C\" {{\n#endif\n"
              f"int {ENTRY_POINT}(const double *in, double *out);\n"
              f"#ifdef __cplusplus\n}}\n#endif\n\n#endif /* {guard} */\n")
    header_path = source.with_suffix(".h")
    with atomic_write(header_path) as file:
        file.write(header)
    with atomic_write(source) as file:
        file.write(generated_c + _wrapper(model, domain, stem))
    return source, header_path
