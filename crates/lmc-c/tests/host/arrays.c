/* Tables made from the arrays of table.h (one translation unit per table.h: both define
 * LMC_TABLE_IMAGE_BYTES). */
#include "arrays.h"

#ifdef LMC_ARRAYS_CONSTANT
#include "fixtures/paper_table.h"
lmc_status make_constant_from_arrays(void *storage, size_t len, const lmc_table **out,
                                     const float **tmax, size_t *n_tmax, const float **id,
                                     size_t *n_id, lmc_constant_header *header) {
    const lmc_constant_header h = LMC_CONSTANT_HEADER_INIT;
    *header = h;
    *tmax = lmc_tmax_nm;
    *n_tmax = LMC_N_SPEED;
    *id = lmc_id_a;
    *n_id = LMC_N_SPEED * LMC_N_TORQUE;
    return lmc_table_from_constant_arrays(storage, len, &h, lmc_tmax_nm, LMC_N_SPEED, lmc_id_a,
                                          LMC_N_SPEED * LMC_N_TORQUE, out);
}
#else
#include "fixtures/pm270l8_table.h"
static const float *const arrays[LMC_FLUX_N_ARRAYS] = LMC_FLUX_ARRAYS_INIT;
static const size_t lengths[LMC_FLUX_N_ARRAYS] = LMC_FLUX_LENGTHS_INIT;
lmc_status make_flux_from_arrays(void *storage, size_t len, const lmc_table **out,
                                 const float *const **a, const size_t **n, size_t *n_arrays,
                                 lmc_flux_header *header) {
    const lmc_flux_header h = LMC_FLUX_HEADER_INIT;
    *header = h;
    *a = arrays;
    *n = lengths;
    *n_arrays = LMC_FLUX_N_ARRAYS;
    return lmc_table_from_flux_arrays(storage, len, &h, arrays, lengths, LMC_FLUX_N_ARRAYS,
                                      out);
}
#endif
