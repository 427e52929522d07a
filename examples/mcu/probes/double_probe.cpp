// Link-guard probe: float code promoted to double pulls in __aeabi_d* helpers, so the post-link
// check must reject it (ctest "mcu: link guard rejects double precision").
extern "C" int app_main() {
  volatile float x = 1.5f;
  volatile double y = static_cast<double>(x) * 3.25;
  return y > 4.0 ? 0 : 1;
}
