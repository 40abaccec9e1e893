"""Pieces the scenario plots share: the FSM state axis, event markers and saving a figure."""
import os

FSM_STATE_NAMES = ("idle", "calibrating", "engaged", "collision")  # AdmittanceStatus.state


def fsm_state_axis(ax, t, state):
    """Draws the admittance FSM state over t as a step plot with the state names as ticks."""
    ax.step(t, state, where="post")
    ax.set_yticks(list(range(len(FSM_STATE_NAMES))))
    ax.set_yticklabels(list(FSM_STATE_NAMES))


def mark_events(axes, metrics, keys):
    """Grids each axis and marks the times metrics[key] of the events in `keys` that happened
    (keys missing from metrics are skipped) with dashed vertical lines."""
    for ax in axes:
        ax.grid(True)
        for key in keys:
            if key in metrics:
                ax.axvline(metrics[key], color="0.5", lw=0.8, ls="--")


def save_figure(fig, out_dir, name, dpi=100):
    """Lays the figure out tightly, writes it to out_dir/name and closes it; returns the path."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
