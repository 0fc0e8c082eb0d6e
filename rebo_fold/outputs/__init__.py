"""Files in memory (``JobResult``) and the one safe writer that puts them on disk."""

from .result import JobResult, OutputFile, OutputSet
from .write import (
    OutputError,
    atomic_write,
    check_file,
    check_folder,
    check_result,
    save_figure,
    write_file,
    write_result,
)

__all__ = ["JobResult", "OutputError", "OutputFile", "OutputSet", "atomic_write", "check_file", "check_folder",
           "check_result", "save_figure", "write_file", "write_result"]
