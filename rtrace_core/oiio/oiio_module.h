/* oiio_module.h: the C interface of the qsr_oiio module (OpenImageIO reading, writing and the two
   image algorithms recon takes from it), loaded by rtrace_core/image_oiio.cpp only when a run
   needs it. */
#ifndef QSR_OIIO_MODULE_H
#define QSR_OIIO_MODULE_H
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QSR_OIIO_ABI 5

typedef struct QsrImage {
    int width, height, nchannels;
    int alpha, z;  /* channel indices, or -1 */
    int is_float;  /* the file stores floating-point values (float, half or double) */
    float* data;   /* width * height * nchannels, row 0 at the top; free with qsr_oiio_free */
    char** channel_names; /* nchannels names; freed with data */
} QsrImage;

/* What a written image records besides its pixels: channel names (nchannels of them, or NULL for
   OIIO's defaults), string attributes as name, value pairs ended by NULL, and the pixel aspect
   ratio (0: not recorded). */
typedef struct QsrImageMeta {
    const char* const* channel_names;
    const char* const* attributes;
    float pixel_aspect;
} QsrImageMeta;

/* Pixel types for writing. */
enum { QSR_PIXEL_AUTO = 0, QSR_PIXEL_UINT8 = 1, QSR_PIXEL_UINT16 = 2, QSR_PIXEL_FLOAT = 3 };

int qsr_oiio_abi(void);
/* Each returns 0 on success, else writes a message into err (errlen bytes) and returns -1. */
int qsr_oiio_read(const char* path, QsrImage* out, char* err, size_t errlen);
void qsr_oiio_free(QsrImage* img);
int qsr_oiio_writable(const char* path, char* err, size_t errlen);
int qsr_oiio_write(const char* path, int width, int height, int nchannels, const float* data, int type,
                   int alpha, const QsrImageMeta* meta, char* err, size_t errlen);
/* An image open for writing a band of rows at a time, top down (a plane larger than memory):
   what qsr_oiio_write writes, byte for byte, given the rows in order. */
typedef struct QsrImageOut QsrImageOut;
/* Creates path as qsr_oiio_write would (the same format, pixel type, alpha and meta). */
int qsr_oiio_open_write(const char* path, int width, int height, int nchannels, int type, int alpha,
                        const QsrImageMeta* meta, QsrImageOut** out, char* err, size_t errlen);
/* Rows [y0, y1), y0 the first row not yet written, nchannels floats a pixel. */
int qsr_oiio_write_rows(QsrImageOut* out, int y0, int y1, const float* data, char* err, size_t errlen);
/* Finishes the file (every row written) and frees out, also when it fails. */
int qsr_oiio_close_write(QsrImageOut* out, char* err, size_t errlen);
/* Frees out, the file given up (the caller removes it): closed with the rows not written as 0. */
void qsr_oiio_abandon_write(QsrImageOut* out);

/* An image open for reading a band of rows at a time (a guide larger than memory). */
typedef struct QsrImageRows QsrImageRows;
/* Opens path as qsr_oiio_read would read it: *info gets its size, channels, alpha, z and is_float
   (data NULL; channel_names as qsr_oiio_read's, freed with qsr_oiio_free), *band the rows to read
   at a time (about 64: a whole number of a tiled file's rows of tiles). Fails for what it cannot
   read in bands (a deep or volume image), which qsr_oiio_read may still read whole. */
int qsr_oiio_open_rows(const char* path, QsrImage* info, int* band, QsrImageRows** rows, char* err,
                       size_t errlen);
/* Rows [y0, y1) of every channel as floats into data (width * nchannels floats a row, row 0 at the
   top); y0 a multiple of the band, y1 too or the height. */
int qsr_oiio_read_rows(QsrImageRows* rows, int y0, int y1, float* data, char* err, size_t errlen);
void qsr_oiio_close_rows(QsrImageRows* rows);

/* ImageBufAlgo::fillholes_pushpull: rgba (4 floats per pixel, alpha 1 at samples, 0 at holes)
   filled in, as 3 floats per pixel into rgb. */
int qsr_oiio_push_pull(int width, int height, const float* rgba, int threads, float* rgb, char* err,
                       size_t errlen);
/* ImageBufAlgo::compare_Yee(reference, test) of two RGB float images: *failures pixels fail. */
int qsr_oiio_yee(int width, int height, const float* reference, const float* test, float luminance,
                 float fov, int threads, long* failures, char* err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
