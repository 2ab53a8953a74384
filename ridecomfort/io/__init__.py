"""The io layer: matrices and formulas in and out, knowing nothing of vehicles.

====================  ==============================================================
:mod:`.formula`       the restricted formula grammar (no eval, no sympify of user text)
:mod:`.matrixfile`    matrices from a paper or another program, in any format below
:mod:`.latex`         matrices in LaTeX as this program and papers write them
:mod:`.exports`       ``.npz``, ``.mat`` and CSV files of matrices, both ways
:mod:`.matlab`        a bounded reader of MATLAB 5/7 files (scipy's can crash on bad ones)
:mod:`.formats`       text, JSON, LaTeX and HTML renderers of matrices and systems
====================  ==============================================================
"""
