"""Where a figure's artists land on the canvas (display coordinates, pixels), for the tests of
legibility: legends that cover data, lines that hide each other, tick labels."""

import numpy as np


def draw(fig):
    """Lay the figure out as saving it would (tight layout, text extents), without a file."""
    fig.draw_without_rendering()
    return fig


def all_axes(fig) -> list:
    """The figure's axes and their insets."""
    return [a for ax in fig.axes for a in (ax, *ax.child_axes)]


def legends(fig) -> list:
    """Every legend of the figure: the figure's own and each axes'."""
    return list(fig.legends) + [ax.get_legend() for ax in all_axes(fig) if ax.get_legend()]


def visible_points(ax) -> np.ndarray:
    """(N, 2) display coordinates of every plotted vertex and marker inside ``ax``'s frame.

    Lines are taken at their vertices and at 20 points between each pair, so that a legend
    over a straight segment is caught; scatter offsets as they are. Points clipped by the
    axes (outside its frame) are not seen and are dropped.
    """
    points = []
    for line in ax.get_lines():
        xy = np.asarray(line.get_xydata(), dtype=float)
        if len(xy) > 1:
            t = np.linspace(0.0, 1.0, 21)[:, None, None]
            xy = (xy[:-1] * (1 - t) + xy[1:] * t).reshape(-1, 2)
        points.append(line.get_transform().transform(xy))
    for collection in ax.collections:
        offsets = np.asarray(collection.get_offsets(), dtype=float)
        if offsets.size:
            points.append(collection.get_offset_transform().transform(offsets))
    if not points:
        return np.empty((0, 2))
    xy = np.vstack(points)
    frame = ax.get_window_extent()
    inside = ((xy[:, 0] >= frame.x0) & (xy[:, 0] <= frame.x1)
              & (xy[:, 1] >= frame.y0) & (xy[:, 1] <= frame.y1))
    return xy[inside & np.all(np.isfinite(xy), axis=1)]


def covered_points(fig) -> dict:
    """{(legend index, axes index): number of plotted points under that legend's box}."""
    draw(fig)
    covered = {}
    for i, legend in enumerate(legends(fig)):
        box = legend.get_window_extent()
        for j, ax in enumerate(all_axes(fig)):
            xy = visible_points(ax)
            n = int(np.sum((xy[:, 0] > box.x0) & (xy[:, 0] < box.x1)
                           & (xy[:, 1] > box.y0) & (xy[:, 1] < box.y1)))
            if n:
                covered[(i, j)] = n
    return covered


def tick_texts(ax) -> list:
    """The text of every tick label drawn on both axes (major and minor)."""
    texts = []
    for axis in (ax.xaxis, ax.yaxis):
        for minor in (False, True):
            texts += [t.get_text() for t in axis.get_ticklabels(minor=minor) if t.get_text()]
    return texts
