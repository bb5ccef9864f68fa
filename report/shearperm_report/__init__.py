"""The method-validation report of a `shearperm reproduce` campaign, as a package.

  common.py    numbers, table cells, the two exceptions (InputProblem: exit 2; NotRun: a note in the report)
  loading.py   OUT/'s files: which stage writes each, the required columns of each CSV, the loader
  tracking.py  values read while a figure draws: NaN or missing ones become the figure's note
  data.py      questions asked of the loaded campaign (strains, axes, the paper's entries, D50, ...)
  vti.py       VTK XML ImageData reader (fields/*.vti)
  style.py     drawing helpers shared by the figures
  figures/     one module per figure (figures.ALL lists them in report order)
  tables.py    HTML tables: run, headline, cross-checks, stages, calibration studies
  html.py      the page: figures with captions and notes, sections, the atomic write
  cli.py       the command line of report/generate.py
"""
