#ifndef ARRAYS_H
#define ARRAYS_H
#include "lmc.h"
lmc_status make_constant_from_arrays(void *storage, size_t len, const lmc_table **out,
                                     const float **tmax, size_t *n_tmax, const float **id,
                                     size_t *n_id, lmc_constant_header *header);
lmc_status make_flux_from_arrays(void *storage, size_t len, const lmc_table **out,
                                 const float *const **a, const size_t **n, size_t *n_arrays,
                                 lmc_flux_header *header);
#endif
