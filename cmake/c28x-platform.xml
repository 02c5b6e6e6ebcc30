<?xml version="1"?>
<!-- TMS320C28x (TI cl2000, COFF ABI, large memory model) for cppcheck's
     the platform option. Sizes are in units of char, and char is 16 bits:
     short, int 16 bits; long, float, double 32 bits (COFF); long long and
     long double 64 bits; pointers and size_t 32 bits (large memory model). -->
<platform>
  <char_bit>16</char_bit>
  <default-sign>signed</default-sign>
  <sizeof>
    <bool>1</bool>
    <short>1</short>
    <int>1</int>
    <long>2</long>
    <long-long>4</long-long>
    <float>2</float>
    <double>2</double>
    <long-double>4</long-double>
    <pointer>2</pointer>
    <size_t>2</size_t>
    <wchar_t>1</wchar_t>
  </sizeof>
</platform>
