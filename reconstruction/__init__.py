"""Reconstruction: from rest positions and damage back to the impact speeds, with a confidence region."""

from .case import PARAMETERS, Case, Unknown, case_from_dict, load_case
from .errors import CaseError
from .evidence import Evidence
from .fit import REPRODUCED, Fit, fit, refine, refit, reproduced, residuals
from .forward import scenario_for, simulate_candidate
from .reconstruct import Reconstruction, reconstruct
from .region import Region, monte_carlo
from .report import FORMAT, SCHEMA_VERSION, build_report, dumps, report_schema, validate_report

__all__ = [
    "FORMAT",
    "PARAMETERS",
    "REPRODUCED",
    "SCHEMA_VERSION",
    "Case",
    "CaseError",
    "Evidence",
    "Fit",
    "Reconstruction",
    "Region",
    "Unknown",
    "build_report",
    "case_from_dict",
    "dumps",
    "fit",
    "load_case",
    "monte_carlo",
    "reconstruct",
    "refine",
    "refit",
    "report_schema",
    "reproduced",
    "residuals",
    "scenario_for",
    "simulate_candidate",
    "validate_report",
]
