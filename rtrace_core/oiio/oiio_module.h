/* oiio_module.h: the C interface of the qsr_oiio module (OpenImageIO reading and writing), loaded
   with dlopen by selective/guide.cpp only when a file needs it. */
#ifndef QSR_OIIO_MODULE_H
#define QSR_OIIO_MODULE_H
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define QSR_OIIO_ABI 2

typedef struct QsrImage {
    int width, height, nchannels;
    int alpha, z;  /* channel indices, or -1 */
    float* data;   /* width * height * nchannels, row 0 at the top; free with qsr_oiio_free */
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

#ifdef __cplusplus
}
#endif
#endif
