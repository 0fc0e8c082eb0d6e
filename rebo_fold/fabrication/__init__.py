"""Fabrication bundles: every part of a job nested on the cutter's sheets.

``project`` reads and validates a project file (parts, materials, machine,
output); ``parts`` turns its entries into ``Part`` drawings (springs here;
other modules register their own kinds); ``nesting`` places parts on as few
sheets as possible (rectpack); ``sheet`` combines the placed parts into one
sheet ``Drawing`` for the SVG/DXF exporters; ``pdf`` draws true-size and
tiled PDFs; ``jobsheet`` writes what to cut, score and fold in which order;
``bundle`` puts it all in one ``OutputSet``.  Units: mm.
"""
