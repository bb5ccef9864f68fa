"""One module per figure. Each has SECTION, NUMBER (the paper's figure number, None for the others), FILE
(the PNG), TITLE and draw(c) -> (matplotlib figure, caption); draw raises NotRun when its inputs cannot make
the figure. ALL lists them in report order."""
from . import (calib_dem_rate, calib_dem_stability, calib_dem_timestep, calib_lbm_stability, calib_lbm_voxel,
               calib_voxel_measures, fig03_strength, fig04_mean_stress, fig05_porosity_dilation,
               fig06_coordination_sliding, fig08_profiles, fig09_fabric_rose, fig11_rev, fig12_cell_measures,
               fig13_velocity, fig14_kozeny_carman, fig15_upscaling, fig16_anisotropy, shear_waves, specimen, stage_graph)

PAPER_FIGURES = [fig03_strength, fig04_mean_stress, shear_waves, fig05_porosity_dilation, fig06_coordination_sliding,
                 fig08_profiles, fig09_fabric_rose, fig11_rev, fig12_cell_measures, fig13_velocity,
                 fig14_kozeny_carman, fig15_upscaling, fig16_anisotropy, specimen]
STAGES = [stage_graph]
CALIBRATIONS = [calib_voxel_measures, calib_lbm_voxel, calib_lbm_stability, calib_dem_timestep, calib_dem_rate, calib_dem_stability]
ALL = PAPER_FIGURES + STAGES + CALIBRATIONS
