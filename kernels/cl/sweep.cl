/* sweep.cl — OpenCL entry points of one sweep: index -> bounds check -> call kernels/sweep.h.
 * Lines are gid(0) + first_line; nodes along the line are gid(1). The scratch arrays (fc, fu, fv, flg) and
 * the line flags have the grid's layout. Geometry arguments are those of scarp_grid_line(). */
#include "../sweep.h"

#define SCARP_CL_LINE_ARGS int first_line, int nlines, long line_step, long stride, long ds_line_step, int n

__kernel void scarp_cl_line_flag(__global const scarp_real* cel, __global uchar* line_wet, SCARP_CL_LINE_ARGS,
                                 scarp_real celmin) {
  int l = (int)get_global_id(0);
  if (l >= nlines) return;
  scarp_line L = scarp_grid_line(first_line + l, line_step, stride, ds_line_step, n);
  line_wet[l] = (uchar)scarp_line_is_wet(cel, L, celmin);
}

__kernel void scarp_cl_front(__global const scarp_real* cel, __global const scarp_real* un, __global const scarp_real* ut,
                             __global const scarp_real* dep, __global scarp_real* fc, __global scarp_real* fu,
                             __global scarp_real* fv, __global uchar* flg, __global const uchar* line_wet,
                             SCARP_CL_LINE_ARGS, scarp_real dt, scarp_real celmin, scarp_real min_flow_depth_m, scarp_real manning_n_squared) {
  int l = (int)get_global_id(0), k = (int)get_global_id(1);
  if (l >= nlines || k >= n || !line_wet[l]) return;
  scarp_sweep_params sp = {dt, celmin, min_flow_depth_m, manning_n_squared};
  scarp_line L = scarp_grid_line(first_line + l, line_step, stride, ds_line_step, n);
  scarp_front_node(cel, un, ut, dep, fc, fu, fv, flg, L, sp, k);
}

__kernel void scarp_cl_update(__global const scarp_real* fc, __global const scarp_real* fu, __global const scarp_real* fv,
                              __global const uchar* flg, __global const scarp_real* dep, __global const scarp_real* ds,
                              __global const scarp_real* curv, __global scarp_real* cel, __global scarp_real* un,
                              __global scarp_real* ut, __global const uchar* line_wet, SCARP_CL_LINE_ARGS,
                              scarp_real dt, scarp_real celmin, scarp_real min_flow_depth_m, scarp_real manning_n_squared) {
  int l = (int)get_global_id(0), k = (int)get_global_id(1);
  if (l >= nlines || k >= n || !line_wet[l]) return;
  scarp_sweep_params sp = {dt, celmin, min_flow_depth_m, manning_n_squared};
  scarp_line L = scarp_grid_line(first_line + l, line_step, stride, ds_line_step, n);
  scarp_update_node(fc, fu, fv, flg, dep, ds, curv, cel, un, ut, L, sp, k);
}

__kernel void scarp_cl_shore(__global const uchar* flg, __global scarp_real* cel, __global scarp_real* un,
                             __global const uchar* line_wet, SCARP_CL_LINE_ARGS) {
  int l = (int)get_global_id(0), k = (int)get_global_id(1);
  if (l >= nlines || k >= n || !line_wet[l]) return;
  scarp_line L = scarp_grid_line(first_line + l, line_step, stride, ds_line_step, n);
  scarp_shore_node(flg, cel, un, L, k);
}

/* gid(1) = 0: low end (west/south), 1: high end (east/north). has_forcing = 0: still water outside.
 * low_edge / high_edge = 0: that end is not the grid's edge (a block's end inside the whole grid): not run. */
__kernel void scarp_cl_edge(__global const scarp_real* fc, __global const scarp_real* fu, __global const scarp_real* fv,
                            __global const uchar* flg, __global const scarp_real* dep, __global const scarp_real* ds,
                            __global const scarp_real* curv, __global scarp_real* cel, __global scarp_real* un,
                            __global scarp_real* ut, __global const uchar* line_wet, __global const scarp_real* force_low,
                            __global const scarp_real* force_high, int has_forcing, int along, int low_edge,
                            int high_edge, SCARP_CL_LINE_ARGS,
                            scarp_real dt, scarp_real celmin, scarp_real min_flow_depth_m, scarp_real manning_n_squared) {
  int l = (int)get_global_id(0), end = (int)get_global_id(1);
  if (l >= nlines || end > 1 || !line_wet[l] || !(end ? high_edge : low_edge)) return;
  scarp_sweep_params sp = {dt, celmin, min_flow_depth_m, manning_n_squared};
  int line = first_line + l;
  scarp_line L = scarp_grid_line(line, line_step, stride, ds_line_step, n);
  scarp_forcing b = {SCARP_C(0.0), SCARP_C(0.0), SCARP_C(0.0)};
  if (has_forcing) b = scarp_line_forcing(end ? force_high : force_low, line, along);
  scarp_edge_node(fc, fu, fv, flg, dep, ds, curv, cel, un, ut, L, sp, end ? n - 1 : 0, b);
}

__kernel void scarp_cl_max(__global const scarp_real* cel, __global const scarp_real* xvel, __global const scarp_real* yvel,
                           __global scarp_real* hmax, __global scarp_real* velmax, long nodes) {
  long i = (long)get_global_id(0);
  if (i >= nodes) return;
  scarp_max_node(cel, xvel, yvel, hmax, velmax, i);
}

__kernel void scarp_cl_arrival(__global const scarp_real* cel, __global const scarp_real* dep,
                               __global scarp_real* arrival, scarp_real celmin, scarp_real threshold, scarp_real t,
                               long nodes) {
  long i = (long)get_global_id(0);
  if (i >= nodes) return;
  scarp_arrival_node(cel, dep, arrival, celmin, threshold, t, i);
}
